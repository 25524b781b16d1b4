// The report as DICOM (GDCM): an Encapsulated PDF instance and the key images as Secondary
// Capture instances, in the volume's study; and writeReport, which writes any of the formats.

#include <QDateTime>
#include <cstdio>
#include <memory>
#include <sstream>

#include <gdcmAttribute.h>
#include <gdcmDataElement.h>
#include <gdcmFileMetaInformation.h>
#include <gdcmUIDGenerator.h>
#include <gdcmWriter.h>

#include "ReportPrivate.h"
#include "viren/core/AtomicFile.h"
#include "viren/core/CliArgs.h"
#include "viren/core/Error.h"
#include "viren/report/Report.h"

namespace viren::report {

namespace {

void put(gdcm::DataSet& ds, std::uint16_t group, std::uint16_t element, gdcm::VR vr,
         std::string value) {
  // DICOM values have even lengths: UIDs padded with a NUL, text with a space.
  if (value.size() % 2) value += vr == gdcm::VR::UI ? '\0' : ' ';
  gdcm::DataElement de(gdcm::Tag(group, element));
  de.SetVR(vr);
  de.SetByteValue(value.data(), static_cast<std::uint32_t>(value.size()));
  ds.Replace(de);
}

void putBinary(gdcm::DataSet& ds, std::uint16_t group, std::uint16_t element, std::string bytes) {
  if (bytes.size() % 2) bytes += '\0';
  gdcm::DataElement de(gdcm::Tag(group, element));
  de.SetVR(gdcm::VR::OB);
  de.SetByteValue(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  ds.Replace(de);
}

template <std::uint16_t G, std::uint16_t E>
void putUS(gdcm::DataSet& ds, std::uint16_t v) {
  gdcm::Attribute<G, E> a{v};
  ds.Replace(a.GetAsDataElement());
}

std::string newUid() {
  gdcm::UIDGenerator g;
  return g.Generate();
}

// The patient, study, equipment and SOP common attributes every instance carries.
void common(gdcm::DataSet& ds, const ReportContent::Dicom& d, const std::string& studyUid,
            const std::string& seriesUid, const char* sopClass, const char* modality,
            int seriesNumber, int instanceNumber, const QDateTime& now, bool anonymized) {
  put(ds, 0x0008, 0x0005, gdcm::VR::CS, "ISO_IR 192");  // UTF-8
  put(ds, 0x0008, 0x0016, gdcm::VR::UI, sopClass);
  put(ds, 0x0008, 0x0018, gdcm::VR::UI, newUid());
  put(ds, 0x0008, 0x0020, gdcm::VR::DA, d.studyDate);
  put(ds, 0x0008, 0x0023, gdcm::VR::DA, now.toString("yyyyMMdd").toStdString());
  put(ds, 0x0008, 0x0030, gdcm::VR::TM, "");
  put(ds, 0x0008, 0x0033, gdcm::VR::TM, now.toString("HHmmss").toStdString());
  put(ds, 0x0008, 0x0050, gdcm::VR::SH, "");
  put(ds, 0x0008, 0x0060, gdcm::VR::CS, modality);
  put(ds, 0x0008, 0x0064, gdcm::VR::CS, "WSD");  // workstation
  put(ds, 0x0008, 0x0070, gdcm::VR::LO, "VirEn");
  put(ds, 0x0008, 0x0080, gdcm::VR::LO, d.institutionName);
  put(ds, 0x0008, 0x0090, gdcm::VR::PN, "");
  put(ds, 0x0008, 0x1030, gdcm::VR::LO, d.studyDescription);
  put(ds, 0x0008, 0x103E, gdcm::VR::LO,
      std::string(sopClass) == kEncapsulatedPdfSopClass ? "Virtual endoscopy report"
                                                        : "Virtual endoscopy key images");
  put(ds, 0x0010, 0x0010, gdcm::VR::PN, anonymized ? "ANONYMIZED" : d.patientName);
  put(ds, 0x0010, 0x0020, gdcm::VR::LO, anonymized ? "" : d.patientId);
  put(ds, 0x0010, 0x0030, gdcm::VR::DA, anonymized ? "" : d.patientBirthDate);
  put(ds, 0x0010, 0x0040, gdcm::VR::CS, d.patientSex);
  if (anonymized) put(ds, 0x0012, 0x0062, gdcm::VR::CS, "YES");  // Patient Identity Removed
  put(ds, 0x0018, 0x1016, gdcm::VR::LO, "VirEn");
  put(ds, 0x0020, 0x000D, gdcm::VR::UI, studyUid);
  put(ds, 0x0020, 0x000E, gdcm::VR::UI, seriesUid);
  put(ds, 0x0020, 0x0010, gdcm::VR::SH, "");
  put(ds, 0x0020, 0x0011, gdcm::VR::IS, std::to_string(seriesNumber));
  put(ds, 0x0020, 0x0013, gdcm::VR::IS, std::to_string(instanceNumber));
}

std::string part10(gdcm::DataSet& ds) {
  gdcm::Writer w;
  w.GetFile().SetDataSet(ds);
  w.GetFile().GetHeader().SetDataSetTransferSyntax(gdcm::TransferSyntax::ExplicitVRLittleEndian);
  std::ostringstream os;
  w.SetStream(os);
  if (!w.Write()) throw Error("cannot encode the DICOM report");
  return os.str();
}

struct NamedImage {
  std::string view, png;
};

// The key images in the order the .dcm export numbers them: findings in order, then the overview.
std::vector<NamedImage> keyImagesOf(const ReportContent& c) {
  std::vector<NamedImage> out;
  for (const auto& f : c.findings)
    for (const auto& k : f.keyImages)
      out.push_back({"finding " + std::to_string(f.number) + " " + k.view, k.png});
  if (!c.overviewPng.empty()) out.push_back({"overview", c.overviewPng});
  return out;
}

}  // namespace

DicomFiles reportDicom(const ReportContent& c, const std::string& pdf) {
  const QDateTime now = QDateTime::currentDateTime();
  const std::string studyUid =
      c.dicom.studyInstanceUid.empty() ? newUid() : c.dicom.studyInstanceUid;
  DicomFiles out;
  {
    gdcm::DataSet ds;
    common(ds, c.dicom, studyUid, newUid(), kEncapsulatedPdfSopClass, "DOC", 901, 1, now,
           c.anonymized);
    put(ds, 0x0008, 0x002A, gdcm::VR::DT, now.toString("yyyyMMddHHmmss").toStdString());
    // The PDF shows the patient's name and ID unless the report was anonymized.
    put(ds, 0x0028, 0x0301, gdcm::VR::CS, c.anonymized ? "NO" : "YES");
    put(ds, 0x0042, 0x0010, gdcm::VR::ST, "Virtual endoscopy report");
    put(ds, 0x0042, 0x0012, gdcm::VR::LO, "application/pdf");
    // Encapsulated Document Length (UL): the PDF's own length, before the even padding.
    const std::uint32_t n = static_cast<std::uint32_t>(pdf.size());
    const char le[4] = {static_cast<char>(n & 0xff), static_cast<char>((n >> 8) & 0xff),
                        static_cast<char>((n >> 16) & 0xff), static_cast<char>((n >> 24) & 0xff)};
    gdcm::DataElement length(gdcm::Tag(0x0042, 0x0015));
    length.SetVR(gdcm::VR::UL);
    length.SetByteValue(le, 4);
    ds.Replace(length);
    putBinary(ds, 0x0042, 0x0011, pdf);
    out.pdfInstance = part10(ds);
  }
  const std::string seriesUid = newUid();
  int instance = 0;
  for (const auto& k : keyImagesOf(c)) {
    const QImage img = detail::decodePng(k.png).convertToFormat(QImage::Format_RGB888);
    if (img.isNull()) throw Error("a key image (" + k.view + ") is not a readable PNG");
    std::string pixels;
    pixels.reserve(static_cast<std::size_t>(img.width()) * img.height() * 3);
    for (int y = 0; y < img.height(); ++y)
      pixels.append(reinterpret_cast<const char*>(img.constScanLine(y)),
                    static_cast<std::size_t>(img.width()) * 3);
    gdcm::DataSet ds;
    common(ds, c.dicom, studyUid, seriesUid, kSecondaryCaptureSopClass, "OT", 902, ++instance, now,
           c.anonymized);
    put(ds, 0x0020, 0x0020, gdcm::VR::CS, "");
    put(ds, 0x0020, 0x4000, gdcm::VR::LT, k.view);  // Image Comments
    put(ds, 0x0028, 0x0004, gdcm::VR::CS, "RGB");
    putUS<0x0028, 0x0002>(ds, 3);
    putUS<0x0028, 0x0006>(ds, 0);
    putUS<0x0028, 0x0010>(ds, static_cast<std::uint16_t>(img.height()));
    putUS<0x0028, 0x0011>(ds, static_cast<std::uint16_t>(img.width()));
    putUS<0x0028, 0x0100>(ds, 8);
    putUS<0x0028, 0x0101>(ds, 8);
    putUS<0x0028, 0x0102>(ds, 7);
    putUS<0x0028, 0x0103>(ds, 0);
    putBinary(ds, 0x7FE0, 0x0010, pixels);
    out.keyImageInstances.push_back(part10(ds));
  }
  return out;
}

std::vector<std::string> reportOutputs(const ReportContent& c, const std::string& out) {
  std::vector<std::string> files{out};
  if (CliArgs::lowerExtension(out) != ".dcm") return files;
  const std::string stem = out.substr(0, out.size() - 4);
  const std::size_t n = keyImagesOf(c).size();
  for (std::size_t i = 1; i <= n; ++i) {
    char suffix[32];
    std::snprintf(suffix, sizeof suffix, "_key%02zu.dcm", i);
    files.push_back(stem + suffix);
  }
  return files;
}

void writeReport(const ReportContent& c, const std::string& out, const Progress::Range& progress) {
  const std::string ext = CliArgs::lowerExtension(out);
  if (ext != ".html" && ext != ".pdf" && ext != ".dcm")
    throw Error("cannot tell the report's format from '" + out + "': use .pdf, .html or .dcm");
  progress.setMessage("writing " + out);
  if (ext == ".html") {
    writeFileAtomically(out, reportHtml(c));
    progress.setFraction(1);
    return;
  }
  const std::string pdf = reportPdf(c);
  progress.setFraction(0.6);
  if (ext == ".pdf") {
    writeFileAtomically(out, pdf);
    progress.setFraction(1);
    return;
  }
  const DicomFiles dicom = reportDicom(c, pdf);
  const std::vector<std::string> names = reportOutputs(c, out);
  std::vector<const std::string*> bytes{&dicom.pdfInstance};
  for (const auto& k : dicom.keyImageInstances) bytes.push_back(&k);
  // Every file finished (written, synced, checked) before any replaces its old one.
  std::vector<std::unique_ptr<AtomicFile>> files;
  for (std::size_t i = 0; i < names.size(); ++i) {
    progress.throwIfCanceled();
    files.push_back(std::make_unique<AtomicFile>(names[i]));
    files.back()->write(*bytes[i]);
    files.back()->finish();
  }
  // The key images first, the report last: an interrupted commit leaves the old report.
  for (std::size_t i = files.size(); i-- > 0;) files[i]->commit();
  progress.setFraction(1);
}

}  // namespace viren::report
