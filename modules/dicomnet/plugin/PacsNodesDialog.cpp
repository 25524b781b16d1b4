#include "PacsNodesDialog.h"

#include <QComboBox>
#include <QDialogButtonBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QSpinBox>
#include <QTableWidget>
#include <QVBoxLayout>
#include <memory>

#include "DicomBrowserUi.h"
#include "viren/core/BackgroundJob.h"

namespace viren {

using namespace dicomnet;

namespace {
enum Column { kName, kAet, kHost, kPort, kRetrieve, kColumns };
QString q(const std::string& s) { return QString::fromStdString(s); }
}  // namespace

PacsNodesDialog::PacsNodesDialog(DicomBrowserUi& owner, QWidget* parent)
    : QDialog(parent), owner_(owner), settings_(owner.nodes().get()) {
  setObjectName("PacsNodesDialog");
  setWindowTitle(tr("PACS Nodes"));
  auto* outer = new QVBoxLayout(this);

  table_ = new QTableWidget(0, kColumns);
  table_->setObjectName("pacsNodeTable");
  table_->setHorizontalHeaderLabels(
      {tr("Name"), tr("AE title"), tr("Host"), tr("Port"), tr("Retrieve")});
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  table_->verticalHeader()->hide();
  table_->horizontalHeader()->setStretchLastSection(true);
  table_->setMinimumWidth(560);
  outer->addWidget(table_, 1);

  auto* rowButtons = new QHBoxLayout;
  auto* add = new QPushButton(tr("Add"));
  add->setObjectName("pacsNodeAdd");
  remove_ = new QPushButton(tr("Remove"));
  remove_->setObjectName("pacsNodeRemove");
  test_ = new QPushButton(tr("Test (C-ECHO)"));
  test_->setObjectName("pacsNodeTest");
  rowButtons->addWidget(add);
  rowButtons->addWidget(remove_);
  rowButtons->addStretch(1);
  rowButtons->addWidget(test_);
  outer->addLayout(rowButtons);
  testResult_ = new QLabel;
  testResult_->setObjectName("pacsNodeTestResult");
  testResult_->setWordWrap(true);
  outer->addWidget(testResult_);

  auto* nodeBox = new QGroupBox(tr("Selected node"));
  auto* form = new QFormLayout(nodeBox);
  name_ = new QLineEdit;
  name_->setObjectName("pacsNodeName");
  aet_ = new QLineEdit;
  aet_->setObjectName("pacsNodeAet");
  aet_->setMaxLength(16);
  host_ = new QLineEdit;
  host_->setObjectName("pacsNodeHost");
  port_ = new QSpinBox;
  port_->setObjectName("pacsNodePort");
  port_->setRange(1, 65535);
  retrieve_ = new QComboBox;
  retrieve_->setObjectName("pacsNodeRetrieve");
  retrieve_->addItems(
      {tr("C-GET (no incoming port needed)"), tr("C-MOVE to this workstation's AE")});
  form->addRow(tr("Name:"), name_);
  form->addRow(tr("Called AE title:"), aet_);
  form->addRow(tr("Host:"), host_);
  form->addRow(tr("Port:"), port_);
  form->addRow(tr("Retrieve by:"), retrieve_);
  outer->addWidget(nodeBox);

  auto* localBox = new QGroupBox(tr("This workstation"));
  auto* localForm = new QFormLayout(localBox);
  localAet_ = new QLineEdit(q(settings_.local.aet));
  localAet_->setObjectName("pacsLocalAet");
  localAet_->setMaxLength(16);
  localPort_ = new QSpinBox;
  localPort_->setObjectName("pacsLocalPort");
  localPort_->setRange(1, 65535);
  localPort_->setValue(settings_.local.port);
  localPort_->setToolTip(
      tr("Where the storage SCP listens during a C-MOVE (the node must know "
         "this AE title at this host and port)"));
  localForm->addRow(tr("Calling AE title:"), localAet_);
  localForm->addRow(tr("Incoming port (C-MOVE):"), localPort_);
  outer->addWidget(localBox);

  problem_ = new QLabel;
  problem_->setObjectName("pacsNodeProblem");
  problem_->setWordWrap(true);
  problem_->setStyleSheet("color: #c0392b;");
  outer->addWidget(problem_);
  buttons_ = new QDialogButtonBox(QDialogButtonBox::Ok | QDialogButtonBox::Cancel);
  outer->addWidget(buttons_);

  connect(add, &QPushButton::clicked, this, &PacsNodesDialog::addNode);
  connect(remove_, &QPushButton::clicked, this, &PacsNodesDialog::removeNode);
  connect(test_, &QPushButton::clicked, this, &PacsNodesDialog::testNode);
  connect(table_, &QTableWidget::currentCellChanged, this, [this](int row) { selectRow(row); });
  for (QLineEdit* e : {name_, aet_, host_, localAet_})
    connect(e, &QLineEdit::textChanged, this, &PacsNodesDialog::editorChanged);
  for (QSpinBox* s : {port_, localPort_})
    connect(s, qOverload<int>(&QSpinBox::valueChanged), this, &PacsNodesDialog::editorChanged);
  connect(retrieve_, qOverload<int>(&QComboBox::currentIndexChanged), this,
          &PacsNodesDialog::editorChanged);
  connect(buttons_, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons_, &QDialogButtonBox::rejected, this, &QDialog::reject);

  fillTable();
  selectRow(settings_.nodes.empty() ? -1 : 0);
  validate();
}

PacsNodesDialog::~PacsNodesDialog() {
  if (echoJob_) {  // bounded by the echo's timeouts
    echoJob_->cancel();
    echoJob_->wait();
  }
}

NodeSettings PacsNodesDialog::settings() const { return settings_; }

void PacsNodesDialog::fillTable() {
  filling_ = true;
  table_->setRowCount(static_cast<int>(settings_.nodes.size()));
  for (int r = 0; r < static_cast<int>(settings_.nodes.size()); ++r) {
    const NodeConfig& n = settings_.nodes[r];
    const QString cells[kColumns] = {q(n.node.name), q(n.node.calledAet), q(n.node.host),
                                     QString::number(n.node.port),
                                     n.useMove ? tr("C-MOVE") : tr("C-GET")};
    for (int c = 0; c < kColumns; ++c) {
      auto* item = table_->item(r, c);
      if (!item) table_->setItem(r, c, item = new QTableWidgetItem);
      item->setText(cells[c]);
    }
  }
  table_->resizeColumnsToContents();
  filling_ = false;
}

void PacsNodesDialog::selectRow(int row) {
  if (filling_) return;
  current_ = row >= 0 && row < static_cast<int>(settings_.nodes.size()) ? row : -1;
  filling_ = true;
  const bool has = current_ >= 0;
  for (QWidget* w :
       std::initializer_list<QWidget*>{name_, aet_, host_, port_, retrieve_, remove_, test_})
    w->setEnabled(has);
  const NodeConfig n = has ? settings_.nodes[current_] : NodeConfig{};
  name_->setText(has ? q(n.node.name) : QString());
  aet_->setText(has ? q(n.node.calledAet) : QString());
  host_->setText(has ? q(n.node.host) : QString());
  port_->setValue(n.node.port);
  retrieve_->setCurrentIndex(n.useMove ? 1 : 0);
  if (has && table_->currentRow() != current_) table_->selectRow(current_);
  filling_ = false;
  testResult_->clear();
}

void PacsNodesDialog::editorChanged() {
  if (filling_) return;
  settings_.local.aet = localAet_->text().toStdString();
  settings_.local.port = localPort_->value();
  if (current_ >= 0) {
    NodeConfig& n = settings_.nodes[current_];
    n.node.name = name_->text().trimmed().toStdString();
    n.node.calledAet = aet_->text().toStdString();
    n.node.host = host_->text().trimmed().toStdString();
    n.node.port = port_->value();
    n.useMove = retrieve_->currentIndex() == 1;
    fillTable();
  }
  validate();
}

void PacsNodesDialog::validate() {
  const QString problem = validateSettings(settings_);
  problem_->setText(problem);
  buttons_->button(QDialogButtonBox::Ok)->setEnabled(problem.isEmpty());
  if (current_ >= 0)
    test_->setEnabled(
        validateNode(settings_.nodes[current_], settings_.nodes, current_).isEmpty() &&
        validateAeTitle(q(settings_.local.aet)).isEmpty() && !echoJob_);
}

void PacsNodesDialog::addNode() {
  NodeConfig n;
  int k = static_cast<int>(settings_.nodes.size()) + 1;
  auto taken = [this](const std::string& name) {
    for (const NodeConfig& c : settings_.nodes)
      if (c.node.name == name) return true;
    return false;
  };
  do n.node.name = "PACS " + std::to_string(k++);
  while (taken(n.node.name));
  n.node.calledAet = "ORTHANC";
  n.node.host = "localhost";
  n.node.port = 4242;
  settings_.nodes.push_back(n);
  fillTable();
  selectRow(static_cast<int>(settings_.nodes.size()) - 1);
  validate();
  name_->setFocus();
  name_->selectAll();
}

void PacsNodesDialog::removeNode() {
  if (current_ < 0) return;
  settings_.nodes.erase(settings_.nodes.begin() + current_);
  fillTable();
  selectRow(std::min(current_, static_cast<int>(settings_.nodes.size()) - 1));
  validate();
}

// Its own short job, not the window's: the dialog is modal (the status bar's Cancel cannot be
// reached), and the echo is bounded by its timeouts.
void PacsNodesDialog::testNode() {
  if (current_ < 0 || echoJob_) return;
  const NodeConfig node = settings_.nodes[current_];
  const LocalAe local = settings_.local;
  testResult_->setText(tr("Testing %1 (%2 at %3:%4)...")
                           .arg(q(node.node.name), q(node.node.calledAet), q(node.node.host))
                           .arg(node.node.port));
  NetOptions options;
  options.connectTimeoutSeconds = 5;
  options.dimseTimeoutSeconds = 5;
  auto* job = new BackgroundJob(tr("C-ECHO"), [node, local, options](Progress&) {
    dicomnet::echo(node.node, local, options);
  });
  job->setParent(this);
  echoJob_ = job;
  test_->setEnabled(false);
  const QString name = q(node.node.name);
  connect(job, &BackgroundJob::finished, this,
          [this, job, name](bool ok, bool, const QString& error) {
            testResult_->setText(ok ? tr("C-ECHO to %1 succeeded.").arg(name)
                                    : tr("C-ECHO to %1 failed: %2").arg(name, error));
            testResult_->setStyleSheet(ok ? "color: #1e8449;" : "color: #c0392b;");
            job->deleteLater();
            echoJob_ = nullptr;
            validate();
          });
  job->start();
}

}  // namespace viren
