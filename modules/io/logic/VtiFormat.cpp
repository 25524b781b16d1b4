#include "viren/io/VtiFormat.h"

#include "viren/core/AtomicFile.h"

#include <vtkAlgorithm.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkExecutive.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLImageDataWriter.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "viren/core/Error.h"

namespace fs = std::filesystem;

namespace viren::io {

namespace {

/// Collects VTK error (and warning) messages of a reader, a writer or the XML parser, so they
/// become an IoError instead of text on stderr; forwards progress and cancel.
class VtkObserver : public vtkCommand {
 public:
  // VTK's reference-counted construction; vtkNew owns the instance.
  static VtkObserver* New() { return new VtkObserver; }
  void Execute(vtkObject* caller, unsigned long event, void* data) override {
    if (event == vtkCommand::ErrorEvent) {
      ++errors;
      if (firstError.empty() && data) firstError = static_cast<const char*>(data);
    } else if (event == vtkCommand::WarningEvent) {
      if (firstWarning.empty() && data) firstWarning = static_cast<const char*>(data);
    } else if (event == vtkCommand::ProgressEvent && progress) {
      if (data) progress->setFraction(*static_cast<double*>(data));
      if (progress->isCanceled()) {
        canceled = true;
        // VTK has no exception to unwind with: the algorithm is asked to stop, and the caller turns
        // `canceled` into viren::Canceled after Update() returns.
        if (auto* alg = vtkAlgorithm::SafeDownCast(caller)) alg->AbortExecuteOn();
      }
    }
  }
  int errors = 0;
  bool canceled = false;
  std::string firstError, firstWarning;
  const Progress::Range* progress = nullptr;
};

/// VTK error texts start with "ERROR: In <file>, line N\nvtkXMLImageDataReader (0x...): ";
/// keep the part after the object prefix.
std::string cleanVtkMessage(std::string m) {
  auto pos = m.find("): ");
  if (pos != std::string::npos) m = m.substr(pos + 3);
  while (!m.empty() && (m.back() == '\n' || m.back() == ' ')) m.pop_back();
  std::replace(m.begin(), m.end(), '\n', ' ');
  return m;
}

// ".VTI" and ".vti" alike.
std::string lowerExtension(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

// The first 1 KB holds the XML declaration and the <VTKFile> tag; its type attribute tells a
// .vti from the other VTK XML formats (PolyData, UnstructuredGrid), whatever the file name.
int VtiReader::canRead(const std::string& path) const {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return 0;
  std::ifstream in(path, std::ios::binary);
  std::string head(1024, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(std::max<std::streamsize>(0, in.gcount())));
  const auto vtkFile = head.find("<VTKFile");
  if (vtkFile != std::string::npos) {
    const auto tagEnd = head.find('>', vtkFile);
    const std::string tag =
        head.substr(vtkFile, tagEnd == std::string::npos ? std::string::npos : tagEnd - vtkFile);
    if (tag.find("type=\"ImageData\"") != std::string::npos ||
        tag.find("type='ImageData'") != std::string::npos)
      return 2;
  }
  return lowerExtension(path) == ".vti" ? 1 : 0;
}

Volume VtiReader::read(const std::string& path, const Progress::Range& progress,
                       const ReadOptions& /*options*/) const {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw IoError("no such file: " + path);
  progress.throwIfCanceled();
  {
    // VTK reads appended data by offset and does not notice a file cut after the data; a
    // complete file ends with the closing tag.
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    const std::streamoff size = in ? static_cast<std::streamoff>(in.tellg()) : 0;
    std::string tail(static_cast<std::size_t>(std::min<std::streamoff>(size, 256)), '\0');
    in.seekg(size - static_cast<std::streamoff>(tail.size()));
    in.read(tail.data(), static_cast<std::streamsize>(tail.size()));
    if (!in || tail.find("</VTKFile>") == std::string::npos)
      throw IoError("cannot read VTK image file '" + path +
                    "': the file is truncated or not a VTK XML file (no closing </VTKFile>)");
  }

  // Errors arrive from the reader, its executive, and its XML parser, each through its own
  // observer hook; all go to one observer so the first message becomes the IoError.
  vtkNew<vtkXMLImageDataReader> reader;
  vtkNew<VtkObserver> observer;
  observer->progress = &progress;
  reader->AddObserver(vtkCommand::ErrorEvent, observer);
  reader->AddObserver(vtkCommand::WarningEvent, observer);
  reader->AddObserver(vtkCommand::ProgressEvent, observer);
  reader->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, observer);
  reader->SetReaderErrorObserver(observer);
  reader->SetParserErrorObserver(observer);
  reader->SetFileName(path.c_str());
  progress.setMessage("Reading " + fs::path(path).filename().string());
  reader->Update();
  if (observer->canceled) throw Canceled();

  auto fail = [&](const std::string& why) -> IoError {
    return IoError("cannot read VTK image file '" + path + "': " + why);
  };
  if (observer->errors > 0 || reader->GetErrorCode() != 0) {
    std::string why = observer->firstError.empty() ? std::string("the VTK reader failed")
                                                   : cleanVtkMessage(observer->firstError);
    throw fail(why + " (truncated or corrupt file?)");
  }
  vtkImageData* image = reader->GetOutput();
  if (!image) throw fail("no image data");
  int ext[6];
  image->GetExtent(ext);
  ImageGeometry g;
  for (int a = 0; a < 3; ++a) {
    const std::int64_t n = static_cast<std::int64_t>(ext[2 * a + 1]) - ext[2 * a] + 1;
    if (n <= 0) throw fail("empty extent");
    g.dimensions[a] = n;
  }
  // A file without an active scalars attribute still gets read when it has any point array:
  // the first one is taken.
  vtkDataArray* array = image->GetPointData()->GetScalars();
  if (!array && image->GetPointData()->GetNumberOfArrays() > 0)
    array = image->GetPointData()->GetArray(0);
  if (!array) throw fail("no point-data scalars");
  if (array->GetNumberOfComponents() != 1)
    throw fail("the scalars have " + std::to_string(array->GetNumberOfComponents()) +
               " components per voxel; only single-component volumes are supported");
  if (array->GetNumberOfTuples() != g.voxelCount())
    throw fail("the scalar array has " + std::to_string(array->GetNumberOfTuples()) +
               " values for " + std::to_string(g.voxelCount()) + " voxels");
  ScalarType type;
  try {
    type = fromVtkScalarType(array->GetDataType());
  } catch (const Error& e) {
    throw fail(e.what());
  }

  // VTK 9 image data carry a direction matrix; VirEn's geometry is the same origin + D diag(s)
  // index mapping, but with index 0 at the first stored point, positive spacing and the extent
  // start folded into the origin.
  double origin[3], spacing[3];
  image->GetOrigin(origin);
  image->GetSpacing(spacing);
  const vtkMatrix3x3* m = image->GetDirectionMatrix();
  Mat3 d;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) d[r * 3 + c] = m ? m->GetElement(r, c) : (r == c ? 1.0 : 0.0);
  // World position of the first stored point (extent start), then positive spacing.
  Vec3 start{spacing[0] * ext[0], spacing[1] * ext[2], spacing[2] * ext[4]};
  Vec3 shift = matVec(d, start);
  for (int a = 0; a < 3; ++a) g.origin[a] = origin[a] + shift[a];
  for (int c = 0; c < 3; ++c) {
    if (!std::isfinite(spacing[c]) || spacing[c] == 0.0)
      throw fail("invalid spacing " + std::to_string(spacing[c]));
    if (spacing[c] < 0) {
      spacing[c] = -spacing[c];
      for (int r = 0; r < 3; ++r) d[r * 3 + c] = -d[r * 3 + c];
    }
    g.spacing[c] = spacing[c];
  }
  g.direction = d;
  if (std::string why = g.validate(); !why.empty()) {
    // Accept directions that are orthonormal up to rounding of the text in the file.
    ImageGeometry fixed = g;
    fixed.orthonormalizeDirection();
    if (!fixed.approxEquals(g, 1e-3) || !fixed.validate().empty()) throw fail(why);
    g = fixed;
  }

  // One copy from VTK's array into the Volume's own storage: the reader (and its array) is
  // destroyed when this function returns.
  Volume volume(g, type);
  std::memcpy(volume.data(), array->GetVoidPointer(0), volume.byteSize());
  volume.invalidateRange();
  VolumeMetadata& md = volume.metadata();
  md.sourceFormat = "VTI";
  md.sourcePath = path;
  if (array->GetName() && *array->GetName()) md.extra["array_name"] = array->GetName();
  progress.setFraction(1.0);
  return volume;
}

// The Volume's own vtkImageData is not written directly: a new image with the geometry set
// explicitly (direction matrix included) and a shallow copy of the scalars avoids renaming or
// otherwise touching the array the rest of the application is using.
void VtiWriter::write(const Volume& volume, const std::string& path,
                      const Progress::Range& progress) const {
  const ImageGeometry& g = volume.geometry();
  if (g.voxelCount() <= 0 || !volume.image() || !volume.image()->GetPointData()->GetScalars())
    throw IoError("cannot write an empty volume to '" + path + "'");
  progress.throwIfCanceled();

  vtkNew<vtkImageData> image;
  image->SetDimensions(static_cast<int>(g.dimensions[0]), static_cast<int>(g.dimensions[1]),
                       static_cast<int>(g.dimensions[2]));
  image->SetOrigin(g.origin.data());
  image->SetSpacing(g.spacing.data());
  image->SetDirectionMatrix(g.direction.data());
  vtkDataArray* src = volume.image()->GetPointData()->GetScalars();
  vtkSmartPointer<vtkDataArray> scalars;
  scalars.TakeReference(src->NewInstance());
  scalars->ShallowCopy(src);  // shares the voxels, own name
  scalars->SetName("scalars");
  image->GetPointData()->SetScalars(scalars);

  vtkNew<vtkXMLImageDataWriter> writer;
  vtkNew<VtkObserver> observer;
  observer->progress = &progress;
  writer->AddObserver(vtkCommand::ErrorEvent, observer);
  writer->AddObserver(vtkCommand::WarningEvent, observer);
  writer->AddObserver(vtkCommand::ProgressEvent, observer);
  writer->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, observer);
  writer->SetInputData(image);
  // Into memory first, then through AtomicFile: VTK's XML writers do not survive a full disk
  // (SIGSEGV in VTK 9.1) and would leave a partial file.
  writer->WriteToOutputStringOn();
  // Appended raw binary with zlib compression: the smallest output VTK's XML writer produces,
  // and no base64 pass over the voxels.
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  writer->SetCompressorTypeToZLib();
  progress.setMessage("Writing " + fs::path(path).filename().string());
  const int ok = writer->Write();
  if (observer->canceled) throw Canceled();
  if (!ok || observer->errors > 0 || writer->GetErrorCode() != 0) {
    std::string why = observer->firstError.empty() ? std::string("the VTK writer failed")
                                                   : cleanVtkMessage(observer->firstError);
    throw IoError("cannot write VTK image file '" + path + "': " + why);
  }
  writeFileAtomically(path, writer->GetOutputString());
  progress.setFraction(1.0);
}

}  // namespace viren::io
