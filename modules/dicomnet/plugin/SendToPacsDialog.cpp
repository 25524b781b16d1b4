#include "SendToPacsDialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QDir>
#include <QFileDialog>
#include <QFileInfo>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QMessageBox>
#include <QPushButton>
#include <QRadioButton>
#include <QVBoxLayout>
#include <memory>

#include "BrowserModel.h"
#include "DicomBrowserUi.h"
#include "viren/dicomnet/Dimse.h"
#include "viren/ui/UiModuleInterface.h"

namespace viren {

using namespace dicomnet;

SendToPacsDialog::SendToPacsDialog(DicomBrowserUi& owner, QWidget* parent)
    : QDialog(parent), owner_(owner), studyFiles_(owner.openStudyDicomFiles()) {
  setObjectName("SendToPacsDialog");
  setWindowTitle(tr("Send to PACS"));
  auto* outer = new QVBoxLayout(this);
  auto* nodeRow = new QHBoxLayout;
  nodeRow->addWidget(new QLabel(tr("Send to:")));
  node_ = new QComboBox;
  node_->setObjectName("sendNode");
  for (const NodeConfig& n : owner_.nodes().get().nodes)
    node_->addItem(
        QStringLiteral("%1 (%2 at %3:%4)")
            .arg(QString::fromStdString(n.node.name), QString::fromStdString(n.node.calledAet),
                 QString::fromStdString(n.node.host))
            .arg(n.node.port),
        QString::fromStdString(n.node.name));
  nodeRow->addWidget(node_, 1);
  outer->addLayout(nodeRow);

  study_ =
      new QRadioButton(tr("The open study's DICOM series (%1)")
                           .arg(countOf(static_cast<int>(studyFiles_.size()), "file", "files")));
  study_->setObjectName("sendStudy");
  study_->setEnabled(!studyFiles_.isEmpty());
  study_->setToolTip(studyFiles_.isEmpty() ? tr("The open study was not read from DICOM files")
                                           : QString());
  files_ = new QRadioButton(tr("DICOM files (a report .dcm, key images, any DICOM):"));
  files_->setObjectName("sendFiles");
  outer->addWidget(study_);
  outer->addWidget(files_);
  auto* fileRow = new QHBoxLayout;
  list_ = new QListWidget;
  list_->setObjectName("sendFileList");
  list_->setMinimumSize(460, 120);
  fileRow->addWidget(list_, 1);
  auto* choose = new QPushButton(tr("Choose..."));
  choose->setObjectName("sendChoose");
  fileRow->addWidget(choose, 0, Qt::AlignTop);
  outer->addLayout(fileRow);
  summary_ = new QLabel;
  summary_->setObjectName("sendSummary");
  outer->addWidget(summary_);
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Cancel);
  QPushButton* sendButton = buttons->addButton(tr("Send"), QDialogButtonBox::AcceptRole);
  sendButton->setObjectName("sendButton");
  outer->addWidget(buttons);

  (studyFiles_.isEmpty() ? files_ : study_)->setChecked(true);
  connect(study_, &QRadioButton::toggled, this, &SendToPacsDialog::updateSummary);
  connect(choose, &QPushButton::clicked, this, &SendToPacsDialog::chooseFiles);
  connect(buttons, &QDialogButtonBox::accepted, this, &SendToPacsDialog::send);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  updateSummary();
}

QStringList SendToPacsDialog::filesToSend() const {
  return study_->isChecked() ? studyFiles_ : chosen_;
}

void SendToPacsDialog::chooseFiles() {
  const QStringList picked = QFileDialog::getOpenFileNames(
      this, tr("DICOM files to send"), {}, tr("DICOM files (*.dcm *.DCM *);;All files (*)"));
  if (picked.isEmpty()) return;
  std::vector<std::string> paths;
  for (const QString& p : picked) paths.push_back(p.toStdString());
  chosen_.clear();
  for (const std::string& f : collectDicomFiles(paths)) chosen_ << QString::fromStdString(f);
  list_->clear();
  for (const QString& f : chosen_) list_->addItem(QDir::toNativeSeparators(f));
  files_->setChecked(true);
  updateSummary();
  if (chosen_.size() < picked.size())
    summary_->setText(summary_->text() +
                      tr(" (%1 of the chosen files are not DICOM and are left out)")
                          .arg(picked.size() - chosen_.size()));
}

void SendToPacsDialog::updateSummary() {
  const int n = static_cast<int>(filesToSend().size());
  summary_->setText(countOf(n, "file", "files") + tr(" to send."));
}

void SendToPacsDialog::send() {
  const QStringList list = filesToSend();
  const NodeConfig* found = owner_.nodes().find(node_->currentData().toString());
  if (list.isEmpty() || !found) {
    summary_->setText(found ? tr("Nothing to send: choose DICOM files first.")
                            : tr("Choose a node."));
    return;
  }
  const NodeConfig node = *found;
  const LocalAe local = owner_.nodes().get().local;
  std::vector<std::string> files;
  for (const QString& f : list) files.push_back(f.toStdString());
  auto result = std::make_shared<StoreResult>();
  const QString name = QString::fromStdString(node.node.name);
  DicomBrowserUi* owner = &owner_;
  owner_.startJob(
      tr("Sending to %1").arg(name),
      [node, local, files, result](Progress& p) {
        *result = store(node.node, local, files, p.range());
      },
      [owner, name, result](bool ok, bool canceled, const QString& error) {
        if (!ok) {
          if (!canceled) owner->showError(tr("Send to %1").arg(name), error);
          return;
        }
        QString text =
            tr("%1 sent to %2.").arg(countOf(result->sent, "instance", "instances"), name);
        if (result->failed) {
          QStringList lines;
          for (const std::string& e : result->errors) lines << QString::fromStdString(e);
          owner->showError(tr("Send to %1").arg(name),
                           text + tr(" %1 failed:").arg(result->failed) + "\n" + lines.join('\n'));
        } else if (owner->ui().interactive && owner->ui().mainWindow) {
          QMessageBox::information(owner->ui().mainWindow, tr("Send to %1").arg(name), text);
        }
      });
  accept();
}

}  // namespace viren
