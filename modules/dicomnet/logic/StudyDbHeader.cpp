/// \file StudyDbHeader.cpp
/// readDicomHeader (StudyDb.h): the attributes the study database keeps, read with DCMTK up to
/// the pixel data (never decoded), after a cheap check that the file is DICOM at all.

#include <dcmtk/config/osconfig.h>  // first: DCMTK's configuration
#include <dcmtk/dcmdata/dcdatset.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcmetinf.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/oflog/oflog.h>

#include <QByteArray>
#include <QCryptographicHash>
#include <QString>
#include <array>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <mutex>

#include "viren/dicomnet/StudyDb.h"

namespace viren::dicomnet {

namespace {

/// DCMTK logs every parse problem of a bad file on stderr; the reader says why itself.
void quietDcmtk() {
  static std::once_flag once;
  std::call_once(once,
                 [] { OFLog::getLogger("dcmtk.dcmdata").setLogLevel(OFLogger::FATAL_LOG_LEVEL); });
}

bool validUtf8(const std::string& s) {
  const QString decoded = QString::fromUtf8(s.data(), static_cast<int>(s.size()));
  return decoded.toUtf8() == QByteArray(s.data(), static_cast<int>(s.size()));
}

std::string trimmed(std::string s) {
  const auto pad = [](char c) { return c == ' ' || c == '\0' || c == '\t' || c == '\r'; };
  while (!s.empty() && pad(s.back())) s.pop_back();
  std::size_t b = 0;
  while (b < s.size() && pad(s[b])) ++b;
  s.erase(0, b);
  // Text that is not UTF-8 after the conversion (a character set DCMTK could not convert, or
  // none declared) is taken as ISO 8859-1, the most common single-byte set.
  if (!validUtf8(s)) s = QString::fromLatin1(s.data(), static_cast<int>(s.size())).toStdString();
  return s;
}

std::string text(DcmItem& item, const DcmTagKey& tag) {
  OFString v;
  if (item.findAndGetOFStringArray(tag, v).bad()) return {};
  return trimmed(std::string(v.c_str(), v.length()));
}

int integer(DcmItem& item, const DcmTagKey& tag) {
  const std::string s = text(item, tag);
  if (s.empty()) return 0;
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (end == s.c_str()) return 0;
  return static_cast<int>(std::max(-1000000000L, std::min(1000000000L, v)));
}

int ushort(DcmItem& item, const DcmTagKey& tag) {
  Uint16 v = 0;
  return item.findAndGetUint16(tag, v).good() ? v : 0;
}

/// A UID of the 2.25 root (a UUID as a decimal number) from a hash of `key`: the same key
/// always gives the same UID.
std::string uidFromKey(const std::string& key) {
  const QByteArray h =
      QCryptographicHash::hash(QByteArray::fromStdString(key), QCryptographicHash::Sha1);
  unsigned __int128 n = 0;
  for (int i = 0; i < 16; ++i) n = (n << 8) | static_cast<unsigned char>(h[i]);
  std::string digits;
  do {
    digits.insert(digits.begin(), static_cast<char>('0' + static_cast<int>(n % 10)));
    n /= 10;
  } while (n != 0);
  return "2.25." + digits;
}

enum class Kind { NotDicom, Part10, RawDataSet };

/// The cheap look at the first bytes: "DICM" at byte 128 (Part 10), or a data set that starts
/// with a group 0002 or 0008 element in little endian (a raw data set, as some archives keep).
Kind sniff(const std::string& path, std::string& why) {
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    why = "cannot be read";
    return Kind::NotDicom;
  }
  std::array<char, 132> b{};
  f.read(b.data(), b.size());
  const std::streamsize n = f.gcount();
  if (n == 0) {
    why = "an empty file";
    return Kind::NotDicom;
  }
  if (n == 132 && std::memcmp(b.data() + 128, "DICM", 4) == 0) return Kind::Part10;
  if (n >= 8 && (b[0] == 0x08 || b[0] == 0x02) && b[1] == 0x00) return Kind::RawDataSet;
  why = "not a DICOM file (no DICM marker at byte 128 and no data set at the start)";
  return Kind::NotDicom;
}

std::optional<DicomHeader> read(const std::string& path, std::string& why) {
  const Kind kind = sniff(path, why);
  if (kind == Kind::NotDicom) return std::nullopt;
  quietDcmtk();
  DcmFileFormat file;
  // Values over 4 KiB (overlays, private blobs) stay in the file; the pixel data is not read.
  const OFCondition status =
      file.loadFileUntilTag(path.c_str(), EXS_Unknown, EGL_noChange, 4096,
                            kind == Kind::Part10 ? ERM_fileOnly : ERM_dataset, DCM_PixelData);
  if (status.bad()) {
    why = std::string("a DICOM file cut or corrupt inside its header (") + status.text() + ")";
    return std::nullopt;
  }
  DcmDataset& ds = *file.getDataset();
  DcmMetaInfo& meta = *file.getMetaInfo();
  const std::string mediaClass = text(meta, DCM_MediaStorageSOPClassUID);
  if (mediaClass == UID_MediaStorageDirectoryStorage || ds.tagExists(DCM_DirectoryRecordSequence)) {
    why = "a DICOMDIR (an index of a medium, not an instance)";
    return std::nullopt;
  }
  // Every text in UTF-8. A character set DCMTK cannot convert leaves the bytes as they are
  // (trimmed() then reads them as ISO 8859-1).
  const std::string charset = text(ds, DCM_SpecificCharacterSet);
  if (!charset.empty() && charset != "ISO_IR 192") (void)ds.convertToUTF8();

  DicomHeader h;
  h.path = std::filesystem::absolute(path).lexically_normal().string();
  h.patientName = text(ds, DCM_PatientName);
  h.patientId = text(ds, DCM_PatientID);
  h.patientBirthDate = text(ds, DCM_PatientBirthDate);
  h.patientSex = text(ds, DCM_PatientSex);
  h.studyInstanceUid = text(ds, DCM_StudyInstanceUID);
  h.studyDate = text(ds, DCM_StudyDate);
  h.studyTime = text(ds, DCM_StudyTime);
  h.studyDescription = text(ds, DCM_StudyDescription);
  h.accessionNumber = text(ds, DCM_AccessionNumber);
  h.seriesInstanceUid = text(ds, DCM_SeriesInstanceUID);
  h.seriesNumber = text(ds, DCM_SeriesNumber);
  h.seriesDescription = text(ds, DCM_SeriesDescription);
  h.modality = text(ds, DCM_Modality);
  h.sopInstanceUid = text(ds, DCM_SOPInstanceUID);
  h.sopClassUid = text(ds, DCM_SOPClassUID);
  // Files that left the instance's own UIDs empty still name them in their meta header.
  if (h.sopInstanceUid.empty()) h.sopInstanceUid = text(meta, DCM_MediaStorageSOPInstanceUID);
  if (h.sopClassUid.empty()) h.sopClassUid = mediaClass;
  if (h.sopInstanceUid.empty()) {
    why = "a DICOM file without a SOP Instance UID";
    return std::nullopt;
  }
  h.instanceNumber = integer(ds, DCM_InstanceNumber);
  h.rows = ushort(ds, DCM_Rows);
  h.columns = ushort(ds, DCM_Columns);
  if (h.studyInstanceUid.empty()) {
    h.studyInstanceUid = uidFromKey("study|" + h.patientId + '|' + h.patientName + '|' +
                                    h.studyDate + '|' + h.studyTime + '|' + h.accessionNumber);
    h.uidSynthesized = true;
  }
  if (h.seriesInstanceUid.empty()) {
    h.seriesInstanceUid =
        uidFromKey("series|" + h.studyInstanceUid + '|' + h.seriesNumber + '|' + h.modality + '|' +
                   h.seriesDescription + '|' + text(ds, DCM_FrameOfReferenceUID));
    h.uidSynthesized = true;
  }
  return h;
}

}  // namespace

std::optional<DicomHeader> readDicomHeader(const std::string& path, std::string* why) {
  std::string reason;
  std::optional<DicomHeader> h;
  try {
    h = read(path, reason);
  } catch (const std::exception& e) {
    reason = std::string("cannot be read: ") + e.what();
    h.reset();
  }
  if (!h && why) *why = reason;
  return h;
}

}  // namespace viren::dicomnet
