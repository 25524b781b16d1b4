#include "InputKeysUi.h"

#include <QGridLayout>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QKeySequenceEdit>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <set>

namespace viren {

namespace {

QString keysText(const QList<QKeySequence>& keys) {
  QStringList t;
  for (const QKeySequence& k : keys) t << k.toString(QKeySequence::NativeText);
  return t.join(", ");
}

/// One key: the first chord of what the editor recorded.
QKeySequence firstKey(const QKeySequence& k) { return k.isEmpty() ? k : QKeySequence(k[0]); }

}  // namespace

InputKeysPage::InputKeysPage(KeyBindings* bindings, QWidget* parent)
    : QWidget(parent), bindings_(bindings) {
  auto* layout = new QVBoxLayout(this);
  if (!bindings_) {
    auto* none = new QLabel(tr("This window has no rebindable keys."), this);
    none->setObjectName("InputKeysNone");
    layout->addWidget(none);
    layout->addStretch(1);
    return;
  }
  filter_ = new QLineEdit(this);
  filter_->setObjectName("InputKeyFilter");
  filter_->setPlaceholderText(tr("Filter by command, context or key"));
  filter_->setClearButtonEnabled(true);
  layout->addWidget(filter_);
  table_ = new QTableWidget(0, 3, this);
  table_->setObjectName("InputKeyTable");
  table_->setHorizontalHeaderLabels({tr("Context"), tr("Command"), tr("Keys")});
  table_->horizontalHeader()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
  table_->horizontalHeader()->setSectionResizeMode(1, QHeaderView::Stretch);
  table_->horizontalHeader()->setSectionResizeMode(2, QHeaderView::ResizeToContents);
  table_->verticalHeader()->hide();
  // Compact rows: there are a hundred commands or so.
  table_->verticalHeader()->setDefaultSectionSize(fontMetrics().height() + 6);
  table_->setSelectionBehavior(QAbstractItemView::SelectRows);
  table_->setSelectionMode(QAbstractItemView::SingleSelection);
  table_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  layout->addWidget(table_, 1);

  auto* editRow = new QHBoxLayout;
  selected_ = new QLabel(tr("Select a command to change its keys."), this);
  selected_->setObjectName("InputKeySelected");
  edit1_ = new QKeySequenceEdit(this);
  edit1_->setObjectName("InputKeyEdit1");
  edit2_ = new QKeySequenceEdit(this);
  edit2_->setObjectName("InputKeyEdit2");
  clear_ = new QPushButton(tr("Clear"), this);
  clear_->setObjectName("InputKeyClear");
  clear_->setToolTip(tr("Leave the command without keys"));
  reset_ = new QPushButton(tr("Reset"), this);
  reset_->setObjectName("InputKeyReset");
  reset_->setToolTip(tr("The command's default keys"));
  editRow->addWidget(selected_, 1);
  editRow->addWidget(new QLabel(tr("Key:"), this));
  editRow->addWidget(edit1_);
  editRow->addWidget(new QLabel(tr("Second key:"), this));
  editRow->addWidget(edit2_);
  editRow->addWidget(clear_);
  editRow->addWidget(reset_);
  layout->addLayout(editRow);
  if (bindings_->commands().empty()) {
    auto* none = new QLabel(tr("No rebindable keys are registered in this window."), this);
    none->setObjectName("InputKeysNone");
    layout->insertWidget(1, none);
  }
  conflictLabel_ = new QLabel(this);
  conflictLabel_->setObjectName("InputKeyConflicts");
  conflictLabel_->setStyleSheet("color: #c00000;");
  conflictLabel_->setWordWrap(true);
  layout->addWidget(conflictLabel_);

  connect(filter_, &QLineEdit::textChanged, this, [this](const QString& text) {
    for (int r = 0; r < table_->rowCount(); ++r) {
      bool match = text.isEmpty();
      for (int c = 0; c < 3 && !match; ++c)
        match = table_->item(r, c)->text().contains(text, Qt::CaseInsensitive);
      table_->setRowHidden(r, !match);
    }
  });
  connect(table_, &QTableWidget::currentCellChanged, this,
          [this](int row, int, int, int) { selectRow(row); });
  connect(edit1_, &QKeySequenceEdit::editingFinished, this, &InputKeysPage::editorsChanged);
  connect(edit2_, &QKeySequenceEdit::editingFinished, this, &InputKeysPage::editorsChanged);
  connect(clear_, &QPushButton::clicked, this, [this] {
    if (!selectedId().isEmpty()) setKeysOf(selectedId(), {});
  });
  connect(reset_, &QPushButton::clicked, this, [this] {
    if (const KeyCommand* c = bindings_->command(selectedId())) setKeysOf(c->id, c->defaults);
  });
  setBindings(currentBindings(*bindings_));
  selectRow(-1);
}

QString InputKeysPage::nameOf(const QString& id) const {
  const KeyCommand* c = bindings_ ? bindings_->command(id) : nullptr;
  return c ? c->name : id;
}

QString InputKeysPage::selectedId() const {
  const int row = table_ ? table_->currentRow() : -1;
  return row < 0 ? QString() : table_->item(row, 0)->data(Qt::UserRole).toString();
}

void InputKeysPage::setBindings(const KeyMap& keys) {
  if (!bindings_) return;
  keys_ = currentBindings(*bindings_);
  for (const auto& [id, k] : keys)
    if (keys_.count(id)) keys_[id] = k;
  rebuildTable();
  updateConflicts();
  selectRow(table_->currentRow());
  emit edited();
}

void InputKeysPage::rebuildTable() {
  const auto& commands = bindings_->commands();
  table_->setRowCount(static_cast<int>(commands.size()));
  for (int r = 0; r < static_cast<int>(commands.size()); ++r) {
    const KeyCommand& c = commands[static_cast<size_t>(r)];
    auto* context = new QTableWidgetItem(c.context);
    context->setData(Qt::UserRole, c.id);
    table_->setItem(r, 0, context);
    table_->setItem(r, 1, new QTableWidgetItem(c.name));
    table_->setItem(r, 2, new QTableWidgetItem);
    updateRow(r);
  }
}

void InputKeysPage::updateRow(int row) {
  const QString id = table_->item(row, 0)->data(Qt::UserRole).toString();
  const KeyCommand* c = bindings_->command(id);
  const QList<QKeySequence>& k = keys_[id];
  QString text = keysText(k);
  if (c && k != c->defaults) text += tr("  (changed)");
  table_->item(row, 2)->setText(text);
}

void InputKeysPage::updateConflicts() {
  conflicts_ = bindings_->conflicts(keys_);
  std::set<QString> ids;
  for (const auto& c : conflicts_) {
    ids.insert(c.first);
    ids.insert(c.second);
  }
  for (int r = 0; r < table_->rowCount(); ++r) {
    const bool bad = ids.count(table_->item(r, 0)->data(Qt::UserRole).toString()) > 0;
    for (int col = 0; col < 3; ++col)
      table_->item(r, col)->setForeground(bad ? QColor(0xc0, 0, 0) : palette().text().color());
  }
  conflictLabel_->setText(conflictText());
  conflictLabel_->setVisible(!conflicts_.empty());
}

QString InputKeysPage::conflictText() const {
  QStringList lines;
  for (const auto& c : conflicts_)
    lines << tr("%1 is both \"%2\" and \"%3\".")
                 .arg(c.key.toString(QKeySequence::NativeText), nameOf(c.first), nameOf(c.second));
  return lines.join('\n');
}

void InputKeysPage::selectRow(int row) {
  const bool any = row >= 0;
  for (QWidget* w : std::initializer_list<QWidget*>{edit1_, edit2_, clear_, reset_})
    w->setEnabled(any);
  updating_ = true;
  if (!any) {
    selected_->setText(tr("Select a command to change its keys."));
    edit1_->clear();
    edit2_->clear();
  } else {
    const QString id = selectedId();
    selected_->setText(nameOf(id));
    const QList<QKeySequence>& k = keys_[id];
    edit1_->setKeySequence(k.value(0));
    edit2_->setKeySequence(k.value(1));
  }
  updating_ = false;
}

void InputKeysPage::editorsChanged() {
  if (updating_ || selectedId().isEmpty()) return;
  QList<QKeySequence> keys;
  for (QKeySequenceEdit* e : {edit1_, edit2_}) {
    const QKeySequence k = firstKey(e->keySequence());
    if (!k.isEmpty() && !keys.contains(k)) keys << k;
  }
  setKeysOf(selectedId(), keys);
}

void InputKeysPage::setKeysOf(const QString& id, const QList<QKeySequence>& keys) {
  if (!bindings_ || !keys_.count(id)) return;
  keys_[id] = keys;
  for (int r = 0; r < table_->rowCount(); ++r)
    if (table_->item(r, 0)->data(Qt::UserRole).toString() == id) updateRow(r);
  updateConflicts();
  if (id == selectedId()) selectRow(table_->currentRow());
  emit edited();
}

}  // namespace viren
