#pragma once
/// \file SendToPacsDialog.h
/// File > Send to PACS...: a node, and what to send - the open study's DICOM files (the
/// series its volumes were read from) or DICOM files the user chooses (a report exported as
/// Encapsulated PDF, key images as Secondary Capture, any DICOM). Send runs C-STORE as a job
/// through UiContext::runJob (progress per instance, cancel) and ends with a summary.

#include <QDialog>
#include <QStringList>

class QComboBox;
class QLabel;
class QListWidget;
class QRadioButton;

namespace viren {

class DicomBrowserUi;

class SendToPacsDialog : public QDialog {
  Q_OBJECT
 public:
  SendToPacsDialog(DicomBrowserUi& owner, QWidget* parent = nullptr);
  /// The files that Send would send now (DICOM files only, folders expanded).
  QStringList filesToSend() const;
  /// Starts the C-STORE job with the dialog's choice and closes the dialog.
  void send();

 private:
  void chooseFiles();
  void updateSummary();

  DicomBrowserUi& owner_;
  QStringList studyFiles_;
  QStringList chosen_;
  QComboBox* node_ = nullptr;
  QRadioButton* study_ = nullptr;
  QRadioButton* files_ = nullptr;
  QListWidget* list_ = nullptr;
  QLabel* summary_ = nullptr;
};

}  // namespace viren
