#include "viren/ui/SaveGuard.h"

#include <QMessageBox>
#include <QString>
#include <QStringList>
#include <filesystem>

#include "viren/core/AtomicFile.h"
#include "viren/core/LabelMap.h"
#include "viren/core/Study.h"
#include "viren/core/StudyItem.h"
#include "viren/core/VolumeIO.h"

namespace viren {

// Every file the open study was read from: volumes and label maps (all their source files,
// e.g. each DICOM slice or a header and its data file) and the files other items were
// loaded from. Save must not silently overwrite any of them.
std::vector<std::string> studySourceFiles(const Study& study) {
  std::vector<std::string> files;
  auto add = [&](const std::shared_ptr<Volume>& v) {
    if (!v) return;
    for (const auto& f : sourceFilesOf(*v)) files.push_back(f);
  };
  for (const auto& item : study.itemsOf<VolumeItem>()) add(item->volume());
  for (const auto& item : study.itemsOf<LabelMapItem>()) add(item->volume());
  // Items read from a file record it in their provenance ("read PATH.json", "read label map").
  for (const auto& item : study.items()) {
    const Provenance& p = item->provenance();
    std::error_code ec;
    // Only when the parameters really name an existing file; other "read" operations may keep
    // other text there.
    if (p.operation.rfind("read", 0) == 0 && !p.parameters.empty() &&
        std::filesystem::is_regular_file(p.parameters, ec))
      files.push_back(p.parameters);
  }
  return files;
}

// Unlike the CLI, which refuses outright, the workstation asks: replacing an original can be
// what the user wants (re-saving an edited label map over itself). No is the default.
bool confirmOutputsAgainstStudy(QWidget* parent, const Study& study,
                                const std::vector<std::string>& outputs, const QString& what) {
  const std::vector<std::string> hit = inputsReplacedBy(outputs, studySourceFiles(study));
  if (hit.empty()) return true;
  QStringList names;
  for (const auto& f : hit) names << QString::fromStdString(f);
  const auto answer = QMessageBox::warning(
      parent, what,
      QObject::tr("Saving here replaces %n file(s) the open study was read from:\n\n%1\n\n"
                  "The study stays as it is in memory, but the original file(s) will be gone. "
                  "Replace them?",
                  nullptr, names.size())
          .arg(names.join("\n")),
      QMessageBox::Yes | QMessageBox::No, QMessageBox::No);
  return answer == QMessageBox::Yes;
}

}  // namespace viren
