#pragma once
// Synthetic DICOM slices written with GDCM, shared by the DICOM reader tests and the load
// benchmark: the image of one slice (size, pixel format, position, orientation, spacing,
// rescale, native pixel data) and the string attributes set beside it. Header-only; the caller
// owns the gdcm::ImageWriter, so that it can change the transfer syntax, add attributes and
// report a failed write in its own way.

#include <gdcmDataElement.h>
#include <gdcmDataSet.h>
#include <gdcmImage.h>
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

}  // namespace viren::test
