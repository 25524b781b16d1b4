#include <QCheckBox>
#include <QComboBox>
#include <QDialog>
#include <QDialogButtonBox>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QMainWindow>
#include <QMessageBox>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QStatusBar>
#include <algorithm>
#include <exception>
#include <memory>

#include "ReportExport.h"
#include "viren/core/AtomicFile.h"
#include "viren/core/BackgroundJob.h"
#include "viren/core/Error.h"
#include "viren/core/Study.h"
#include "viren/report/Report.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

namespace {

QString suffixOf(const QString& format) { return "." + format; }

// The export dialog: format, impression, anonymize, output file. It only collects settings.
class ReportDialog : public QDialog {
 public:
  ReportDialog(const ReportExportSettings& s, QWidget* parent) : QDialog(parent) {
    setWindowTitle(tr("Export report"));
    setObjectName("viren.report.exportDialog");
    auto* form = new QFormLayout(this);
    format_ = new QComboBox(this);
    format_->setObjectName("format");
    format_->addItem(tr("PDF"), "pdf");
    format_->addItem(tr("HTML (self-contained)"), "html");
    format_->addItem(tr("DICOM (Encapsulated PDF and key images)"), "dcm");
    format_->setCurrentIndex(std::max(0, format_->findData(s.format)));
    form->addRow(tr("Format"), format_);
    impression_ = new QPlainTextEdit(s.impression, this);
    impression_->setObjectName("impression");
    impression_->setPlaceholderText(tr("The impression: what the reading found"));
    form->addRow(tr("Impression"), impression_);
    anonymize_ = new QCheckBox(tr("Anonymize (no patient name, ID or birth date)"), this);
    anonymize_->setObjectName("anonymize");
    anonymize_->setChecked(s.anonymize);
    form->addRow(QString(), anonymize_);
    auto* fileRow = new QHBoxLayout;
    file_ = new QLineEdit(s.file, this);
    file_->setObjectName("file");
    auto* browse = new QPushButton(tr("Browse..."), this);
    fileRow->addWidget(file_);
    fileRow->addWidget(browse);
    form->addRow(tr("File"), fileRow);
    auto* buttons = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel, this);
    form->addRow(buttons);
    connect(buttons, &QDialogButtonBox::accepted, this, [this] {
      if (file_->text().trimmed().isEmpty()) {
        QMessageBox::warning(this, tr("Export report"), tr("Choose the report's file."));
        return;
      }
      accept();
    });
    connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
    connect(browse, &QPushButton::clicked, this, [this] {
      const QString fmt = format_->currentData().toString();
      const QString f = QFileDialog::getSaveFileName(this, tr("Export report"), file_->text(),
                                                     fmt == "pdf"    ? tr("PDF (*.pdf)")
                                                     : fmt == "html" ? tr("HTML (*.html)")
                                                                     : tr("DICOM (*.dcm)"));
      if (!f.isEmpty()) file_->setText(f);
    });
    // The file's suffix follows the format.
    connect(format_, QOverload<int>::of(&QComboBox::currentIndexChanged), this, [this] {
      QString f = file_->text();
      if (f.isEmpty()) return;
      const QFileInfo info(f);
      f = info.path() + "/" + info.completeBaseName() + suffixOf(format_->currentData().toString());
      file_->setText(f);
    });
  }
  ReportExportSettings settings() const {
    ReportExportSettings s;
    s.format = format_->currentData().toString();
    s.impression = impression_->toPlainText();
    s.anonymize = anonymize_->isChecked();
    s.file = file_->text().trimmed();
    if (QFileInfo(s.file).suffix().toLower() != s.format) s.file += suffixOf(s.format);
    return s;
  }

 private:
  QComboBox* format_;
  QPlainTextEdit* impression_;
  QCheckBox* anonymize_;
  QLineEdit* file_;
};

}  // namespace

ReportExporter::ReportExporter(UiContext& ui) : ui_(ui) {}

void ReportExporter::openDialog() {
  if (running_) {
    fail(tr("A report is being exported already: wait for it or cancel it."));
    return;
  }
  if (ui_.study.itemsOf<VolumeItem>().empty()) {
    fail(tr("There is nothing to report: open a volume (or a session) first."));
    return;
  }
  ReportExportSettings s = last_;
  if (s.file.isEmpty()) s.file = QDir::homePath() + "/report.pdf";
  ReportDialog dialog(s, ui_.mainWindow);
  if (dialog.exec() != QDialog::Accepted) return;
  start(dialog.settings());
}

void ReportExporter::start(const ReportExportSettings& settings) {
  if (running_) {
    fail(tr("A report is being exported already: wait for it or cancel it."));
    return;
  }
  last_ = settings;
  report::ReportOptions options;
  options.anonymize = settings.anonymize;
  options.impression = settings.impression.toStdString();
  const std::string file = QFileInfo(settings.file).absoluteFilePath().toStdString();
  // On the GUI thread: what the study holds (copied or shared const), and the images that need
  // OpenGL (the overview, the key images a finding lacks), which the GUI thread's context draws.
  auto input = std::make_shared<report::ReportInput>();
  try {
    *input = report::gatherInput(ui_.study);
    report::renderMissingImages(*input, options);
    std::vector<std::string> sources = input->metadata.sourceFiles;
    checkOutputsAgainstInputs({file}, sources);
  } catch (const std::exception& e) {
    fail(QString::fromStdString(e.what()));
    return;
  }
  // Off the GUI thread: the lumen profile, the plot, the encoding and the atomic writes.
  auto* job = new BackgroundJob(tr("Report %1").arg(QFileInfo(settings.file).fileName()),
                                [input, options, file](Progress& p) {
                                  const report::ReportContent c =
                                      report::buildContent(*input, options, p.range(0, 0.6));
                                  p.throwIfCanceled();
                                  report::writeReport(c, file, p.range(0.6, 1));
                                });
  running_ = true;
  const QString shown = QString::fromStdString(file);
  connect(job, &BackgroundJob::finished, this,
          [this, shown](bool ok, bool wasCanceled, const QString& error) {
            running_ = false;
            auto* w = qobject_cast<QMainWindow*>(ui_.mainWindow);
            if (ok) {
              if (w) w->statusBar()->showMessage(tr("Report written to %1").arg(shown), 8000);
              emit exported(shown);
            } else if (wasCanceled) {
              if (w) w->statusBar()->showMessage(tr("Report export canceled"), 5000);
              emit canceled();
            } else {
              fail(error);
            }
          });
  ui_.runJob(job);
}

void ReportExporter::fail(const QString& message) {
  emit failed(message);
  if (ui_.mainWindow) {
    auto* box = new QMessageBox(QMessageBox::Warning, tr("Export report"),
                                tr("The report could not be exported:\n%1").arg(message),
                                QMessageBox::Ok, ui_.mainWindow);
    box->setObjectName("viren.report.exportError");
    box->setAttribute(Qt::WA_DeleteOnClose);
    box->open();
  }
}

}  // namespace viren
