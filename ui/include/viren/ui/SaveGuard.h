#pragma once
/// \file SaveGuard.h
/// The workstation's side of "an output never overwrites its input": before a save, the files
/// it will write are compared with every file the open study was read from (volumes, label
/// maps: headers, detached data files, DICOM slices). When one would be replaced the user is
/// asked (default: No), since the study keeps its voxels in memory and saving over the source is
/// sometimes what a user means; the command line refuses instead.

#include <string>
#include <vector>

class QWidget;
class QString;

namespace viren {

class Study;

/// Every file the study's volumes and label maps were read from.
std::vector<std::string> studySourceFiles(const Study& study);

/// True when saving `outputs` may go ahead: none of them is a source file of the study, or the
/// user confirmed replacing the ones listed. `what` names the save in the title ("Save volume").
bool confirmOutputsAgainstStudy(QWidget* parent, const Study& study,
                                const std::vector<std::string>& outputs, const QString& what);

}  // namespace viren
