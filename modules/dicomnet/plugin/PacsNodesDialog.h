#pragma once
/// \file PacsNodesDialog.h
/// Tools > PACS Nodes...: the nodes (name, called AE title, host, port, retrieve by C-GET or
/// C-MOVE) in a table with an editor for the selected one, the workstation's own AE title and
/// incoming port (C-MOVE), Add / Remove, and "Test (C-ECHO)" of the selected node off the GUI
/// thread with its result in a line. OK is offered only while everything validates
/// (PacsNodes.h); the caller stores settings().

#include <QDialog>
#include <QPointer>

#include "PacsNodes.h"

class QComboBox;
class QDialogButtonBox;
class QLabel;
class QLineEdit;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace viren {

class BackgroundJob;
class DicomBrowserUi;

class PacsNodesDialog : public QDialog {
  Q_OBJECT
 public:
  PacsNodesDialog(DicomBrowserUi& owner, QWidget* parent = nullptr);
  ~PacsNodesDialog() override;
  /// What the dialog holds now (valid when it was accepted).
  dicomnet::NodeSettings settings() const;
  /// Adds a node with default values and selects it for editing.
  void addNode();
  void removeNode();
  /// C-ECHO of the selected node in the background; the result line says how it went.
  void testNode();

 private:
  void fillTable();
  void selectRow(int row);
  void editorChanged();
  void validate();

  DicomBrowserUi& owner_;
  dicomnet::NodeSettings settings_;
  int current_ = -1;
  bool filling_ = false;
  QTableWidget* table_ = nullptr;
  QLineEdit* name_ = nullptr;
  QLineEdit* aet_ = nullptr;
  QLineEdit* host_ = nullptr;
  QSpinBox* port_ = nullptr;
  QComboBox* retrieve_ = nullptr;
  QLineEdit* localAet_ = nullptr;
  QSpinBox* localPort_ = nullptr;
  QPushButton* remove_ = nullptr;
  QPushButton* test_ = nullptr;
  QLabel* problem_ = nullptr;
  QLabel* testResult_ = nullptr;
  QDialogButtonBox* buttons_ = nullptr;
  QPointer<BackgroundJob> echoJob_;
};

}  // namespace viren
