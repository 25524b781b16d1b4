#pragma once
// Synthetic DICOM slices written with GDCM, shared by the DICOM reader tests and the load
// benchmark: the image of one slice (size, pixel format, position, orientation, spacing,
// rescale, native pixel data) and the string attributes set beside it. Header-only; the caller
// owns the gdcm::ImageWriter, so that it can change the transfer syntax, add attributes and
// report a failed write in its own way.

#include <gdcmDataElement.h>
#include <gdcmDataSet.h>
#include <gdcmImage.h>
#include <gdcmImageWriter.h>
#include <gdcmPhotometricInterpretation.h>
#include <gdcmPixelFormat.h>
#include <gdcmTag.h>
#include <gdcmTrace.h>
#include <gdcmTransferSyntax.h>
#include <gdcmVR.h>

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace viren::test {

/// SOP Class UID of CT Image Storage.
inline constexpr const char* kCtImageStorage = "1.2.840.10008.5.1.4.1.1.2";

/// Sets a string attribute, padded to an even length (UIDs with NUL, other VRs with a space).
inline void setDicomString(gdcm::DataSet& ds, std::uint16_t group, std::uint16_t element,
                           gdcm::VR::VRType vr, std::string value) {
  if (value.size() % 2) value.push_back(vr == gdcm::VR::UI ? '\0' : ' ');
  gdcm::DataElement de(gdcm::Tag(group, element));
  de.SetVR(vr);
  de.SetByteValue(value.data(), static_cast<std::uint32_t>(value.size()));
  ds.Replace(de);
}

/// Patient and study identity of a slice (what the views' corner overlays show). Empty values
/// are not written. Values are written as given (padded to an even length by setDicomString),
/// so odd lengths test that the reader trims the padding.
struct DicomIdentity {
  std::string characterSet;      ///< (0008,0005) Specific Character Set, e.g. "ISO_IR 100"
  std::string patientName;       ///< (0010,0010), e.g. "DOE^JANE"
  std::string patientId;         ///< (0010,0020)
  std::string patientBirthDate;  ///< (0010,0030), YYYYMMDD
  std::string patientSex;        ///< (0010,0040)
  std::string studyDate;         ///< (0008,0020), YYYYMMDD
  std::string studyDescription;  ///< (0008,1030)
  std::string seriesNumber;      ///< (0020,0011)
  std::string institutionName;   ///< (0008,0080)
  std::string studyInstanceUid;  ///< (0020,000D); empty: GDCM makes one per file
  std::string accessionNumber;   ///< (0008,0050)
  std::string modality;          ///< (0008,0060), replacing a writer's own (writeSmallCtSlice: CT)
};

/// Writes the non-empty values of `id` into the data set.
inline void setDicomIdentity(gdcm::DataSet& ds, const DicomIdentity& id) {
  const struct {
    std::uint16_t group, element;
    gdcm::VR::VRType vr;
    const std::string& value;
  } tags[] = {{0x0008, 0x0005, gdcm::VR::CS, id.characterSet},
              {0x0010, 0x0010, gdcm::VR::PN, id.patientName},
              {0x0010, 0x0020, gdcm::VR::LO, id.patientId},
              {0x0010, 0x0030, gdcm::VR::DA, id.patientBirthDate},
              {0x0010, 0x0040, gdcm::VR::CS, id.patientSex},
              {0x0008, 0x0020, gdcm::VR::DA, id.studyDate},
              {0x0008, 0x1030, gdcm::VR::LO, id.studyDescription},
              {0x0020, 0x0011, gdcm::VR::IS, id.seriesNumber},
              {0x0008, 0x0080, gdcm::VR::LO, id.institutionName},
              {0x0020, 0x000D, gdcm::VR::UI, id.studyInstanceUid},
              {0x0008, 0x0050, gdcm::VR::SH, id.accessionNumber},
              {0x0008, 0x0060, gdcm::VR::CS, id.modality}};
  for (const auto& t : tags)
    if (!t.value.empty()) setDicomString(ds, t.group, t.element, t.vr, t.value);
}

/// One 2-D slice.
struct DicomSlice {
  unsigned cols = 0, rows = 0;
  gdcm::PixelFormat::ScalarType pixelType = gdcm::PixelFormat::INT16;
  bool monochrome1 = false;
  std::array<double, 3> position{0, 0, 0};              ///< Image Position (Patient)
  std::array<double, 6> orientation{1, 0, 0, 0, 1, 0};  ///< row direction, then column direction
  double colSpacing = 1.0;                              ///< PixelSpacing[1]: along a row
  double rowSpacing = 1.0;                              ///< PixelSpacing[0]: between rows
  double sliceSpacing = 1.0;                            ///< GDCM's default
  double slope = 1.0, intercept = 0.0;
  std::string_view pixels;  ///< stored values, rows x cols, little endian
};

/// Fills `img` (of a gdcm::ImageWriter) with the slice: native pixel data, explicit VR little
/// endian. GDCM's warnings are switched off.
inline void setDicomImage(gdcm::Image& img, const DicomSlice& s) {
  gdcm::Trace::WarningOff();
  img.SetNumberOfDimensions(2);
  img.SetDimension(0, s.cols);
  img.SetDimension(1, s.rows);
  img.SetPixelFormat(gdcm::PixelFormat(s.pixelType));
  img.SetPhotometricInterpretation(s.monochrome1 ? gdcm::PhotometricInterpretation::MONOCHROME1
                                                 : gdcm::PhotometricInterpretation::MONOCHROME2);
  for (unsigned a = 0; a < 3; ++a) img.SetOrigin(a, s.position[a]);  // SetOrigin(double*): 2 only
  img.SetDirectionCosines(s.orientation.data());
  img.SetSpacing(0, s.colSpacing);
  img.SetSpacing(1, s.rowSpacing);
  img.SetSpacing(2, s.sliceSpacing);
  img.SetIntercept(s.intercept);
  img.SetSlope(s.slope);
  gdcm::DataElement pixels(gdcm::Tag(0x7FE0, 0x0010));
  pixels.SetByteValue(s.pixels.data(), static_cast<std::uint32_t>(s.pixels.size()));
  img.SetDataElement(pixels);
  img.SetTransferSyntax(gdcm::TransferSyntax::ExplicitVRLittleEndian);
}

/// Writes slice k of a small axial CT series: `cols` x `rows` int16 voxels of value
/// i + 10 j + 100 k, Image Position Patient (-10, -20, 2 k) mm, 2 mm slice spacing, the given
/// Series Description and Series Instance UID, Instance Number k + 1, and the identity's
/// non-empty values. Returns false when GDCM cannot write the file.
inline bool writeSmallCtSlice(const std::string& file, int k, int cols, int rows,
                              const std::string& description, const std::string& seriesUid,
                              const DicomIdentity& identity = {}) {
  std::vector<std::int16_t> pixels(static_cast<std::size_t>(cols) * rows);
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < cols; ++i)
      pixels[static_cast<std::size_t>(i + cols * j)] =
          static_cast<std::int16_t>(i + 10 * j + 100 * k);
  DicomSlice s;
  s.cols = cols;
  s.rows = rows;
  s.position = {-10, -20, 2.0 * k};
  s.sliceSpacing = 2.0;
  s.pixels = {reinterpret_cast<const char*>(pixels.data()), pixels.size() * 2};
  gdcm::ImageWriter writer;
  setDicomImage(writer.GetImage(), s);
  gdcm::DataSet& ds = writer.GetFile().GetDataSet();
  setDicomString(ds, 0x0008, 0x0016, gdcm::VR::UI, kCtImageStorage);
  setDicomString(ds, 0x0008, 0x0060, gdcm::VR::CS, "CT");
  setDicomString(ds, 0x0008, 0x103E, gdcm::VR::LO, description);
  setDicomString(ds, 0x0020, 0x000E, gdcm::VR::UI, seriesUid);
  setDicomString(ds, 0x0020, 0x0013, gdcm::VR::IS, std::to_string(k + 1));
  setDicomIdentity(ds, identity);
  writer.SetFileName(file.c_str());
  return writer.Write();
}

}  // namespace viren::test
