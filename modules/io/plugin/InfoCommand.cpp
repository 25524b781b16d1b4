#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <ostream>
#include <utility>

#include "IoCommands.h"
#include "viren/core/Error.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/Progress.h"
#include "viren/core/VolumeIO.h"

namespace viren {

// The JSON of `viren-cli info`, a contract for scripts and tests: geometry in world LPS mm
// (origin of voxel 0,0,0, direction row-major with the i, j, k axes as columns), the voxel type
// and range, and the metadata the reader found. Optional keys appear only when present, so a
// consumer can tell "absent" from "empty".
std::string volumeInfoJson(const Volume& v) {
  const ImageGeometry& g = v.geometry();
  auto arr = [](auto begin, auto end) {
    QJsonArray a;
    for (auto it = begin; it != end; ++it) a.append(static_cast<double>(*it));
    return a;
  };
  QJsonObject o;
  o["dimensions"] = arr(g.dimensions.begin(), g.dimensions.end());
  o["spacing"] = arr(g.spacing.begin(), g.spacing.end());
  o["origin"] = arr(g.origin.begin(), g.origin.end());
  o["direction"] = arr(g.direction.begin(), g.direction.end());
  o["orientation"] = QString::fromStdString(orientationCode(g));
  o["scalar_type"] = QString::fromStdString(scalarTypeName(v.scalarType()));
  const auto [mn, mx] = v.range();
  o["range"] = QJsonArray{mn, mx};  // of the finite values
  if (v.scalarType() == ScalarType::Float32 || v.scalarType() == ScalarType::Float64)
    o["non_finite_voxels"] = static_cast<double>(v.nonFiniteCount());  // NaN or infinite
  // JSON numbers are doubles; every count VirEn accepts (at most 2^31 voxels) is exact in one.
  o["voxel_count"] = static_cast<double>(g.voxelCount());
  const VolumeMetadata& m = v.metadata();
  o["format"] = QString::fromStdString(m.sourceFormat);
  o["path"] = QString::fromStdString(m.sourcePath);
  if (!m.modality.empty()) o["modality"] = QString::fromStdString(m.modality);
  if (!m.seriesDescription.empty())
    o["series_description"] = QString::fromStdString(m.seriesDescription);
  if (!m.studyDate.empty()) o["study_date"] = QString::fromStdString(m.studyDate);
  // Patient and study identity (DICOM), each only when the file has it, like the keys above.
  const std::pair<const char*, const std::string*> identity[] = {
      {"patient_name", &m.patientName},
      {"patient_id", &m.patientId},
      {"patient_birth_date", &m.patientBirthDate},
      {"patient_sex", &m.patientSex},
      {"study_description", &m.studyDescription},
      {"series_number", &m.seriesNumber},
      {"institution_name", &m.institutionName}};
  for (const auto& [key, value] : identity)
    if (!value->empty()) o[key] = QString::fromStdString(*value);
  // Reader-specific keys (NRRD key/value pairs, NIfTI codes, warnings) as strings, unparsed.
  if (!m.extra.empty()) {
    QJsonObject extra;
    for (const auto& [k, val] : m.extra)
      extra[QString::fromStdString(k)] = QString::fromStdString(val);
    o["metadata"] = extra;
  }
  return QJsonDocument(o).toJson(QJsonDocument::Indented).toStdString();
}

namespace {
class InfoCommand : public CliCommand {
 public:
  std::string name() const override { return "info"; }
  std::string summary() const override { return "print a volume's geometry and metadata as JSON"; }
  std::string usage() const override {
    return "usage: viren-cli info FILE_OR_DICOM_DIR\n"
           "Reads the volume (DICOM folder, .nii/.nii.gz, .nrrd/.nhdr, .mha/.mhd, .vti) and "
           "prints\n"
           "JSON: dimensions, spacing (mm), origin (world LPS mm of voxel 0,0,0), direction\n"
           "(row-major 3x3, columns are the i, j, k axes), scalar_type, range (of the finite\n"
           "values), non_finite_voxels (float volumes: NaN or infinite voxels), modality,\n"
           "series_description, study_date and, where the file has them (DICOM), patient_name\n"
           "(as stored, e.g. DOE^JANE), patient_id, patient_birth_date, patient_sex,\n"
           "study_description, series_number, institution_name. Reader warnings (e.g. a\n"
           "spacing of nan taken as 1 mm) are in metadata.warning and on stderr. Exit 0, or 2\n"
           "with the reason on stderr for bad input.\n";
  }
  // No options: the argument is the path, so it is checked by count, not parsed.
  int run(const std::vector<std::string>& args, CliContext& ctx) const override {
    if (args.size() != 1) {
      ctx.err << usage();
      return kExitBadInput;
    }
    const Volume v = readInputVolume(ctx, args[0], ctx.progress.range());
    ctx.out << volumeInfoJson(v);
    return kExitOk;
  }
};
}  // namespace

std::unique_ptr<CliCommand> makeInfoCommand() { return std::make_unique<InfoCommand>(); }

}  // namespace viren
