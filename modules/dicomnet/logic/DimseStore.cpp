/// \file DimseStore.cpp
/// C-STORE of files in one association (Dimse.h).

#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcmetinf.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmdata/dcxfer.h>
#include <dcmtk/dcmnet/diutil.h>

#include <set>
#include <utility>

#include "DimseInternal.h"

namespace viren::dicomnet {

using namespace detail;

namespace {

struct Outgoing {
  std::string file, sopClass, transferSyntax;
};

// SOP class and transfer syntax of a file, read without its large values; false with the
// reason in `why` when it is not a DICOM instance.
bool inspect(const std::string& file, Outgoing& out, std::string& why) {
  DcmFileFormat ff;
  const OFCondition cond = ff.loadFile(file.c_str(), EXS_Unknown, EGL_noChange, 256);
  if (cond.bad()) {
    why = "cannot read it as DICOM (" + std::string(cond.text()) + ")";
    return false;
  }
  OFString sopClass, sopInstance, ts;
  ff.getMetaInfo()->findAndGetOFString(DCM_MediaStorageSOPClassUID, sopClass);
  if (sopClass.empty()) ff.getDataset()->findAndGetOFString(DCM_SOPClassUID, sopClass);
  ff.getDataset()->findAndGetOFString(DCM_SOPInstanceUID, sopInstance);
  if (sopInstance.empty())
    ff.getMetaInfo()->findAndGetOFString(DCM_MediaStorageSOPInstanceUID, sopInstance);
  if (sopClass.empty() || sopInstance.empty()) {
    why = "it has no SOP Class UID or SOP Instance UID";
    return false;
  }
  ff.getMetaInfo()->findAndGetOFString(DCM_TransferSyntaxUID, ts);
  if (ts.empty()) ts = DcmXfer(ff.getDataset()->getOriginalXfer()).getXferID();
  out = {file, sopClass, ts};
  return true;
}

bool uncompressed(const std::string& ts) {
  return ts == UID_LittleEndianExplicitTransferSyntax ||
         ts == UID_LittleEndianImplicitTransferSyntax || ts == UID_BigEndianExplicitTransferSyntax;
}

}  // namespace

StoreResult store(const PacsNode& node, const LocalAe& local, const std::vector<std::string>& files,
                  const Progress::Range& progress, const NetOptions& options) {
  StoreResult result;
  auto fail = [&](const std::string& line) {
    ++result.failed;
    if (result.errors.size() < 20) result.errors.push_back(line);
  };
  initDcmtk();
  std::vector<Outgoing> outgoing;
  std::set<std::pair<std::string, std::string>> pairs;
  progress.setBusy("reading " + std::to_string(files.size()) + " files");
  for (const std::string& file : files) {
    Outgoing o;
    std::string why;
    if (!inspect(file, o, why)) {
      fail(file + ": " + why);
      continue;
    }
    outgoing.push_back(o);
    pairs.insert({o.sopClass, o.transferSyntax});
  }
  if (outgoing.empty()) return result;
  if (pairs.size() > 127)
    throw DimseError("the files hold " + std::to_string(pairs.size()) +
                     " combinations of SOP class and transfer syntax; one association takes 127 "
                     "at most: send them in parts");

  Scu scu(node, local, options);
  // One presentation context per SOP class and transfer syntax, so that every file goes as it
  // is; an uncompressed one may also go in the other uncompressed syntaxes.
  for (const auto& [sopClass, ts] : pairs) {
    OFList<OFString> syntaxes;
    syntaxes.push_back(ts.c_str());
    if (uncompressed(ts))
      for (const char* other :
           {UID_LittleEndianExplicitTransferSyntax, UID_LittleEndianImplicitTransferSyntax})
        if (ts != other) syntaxes.push_back(other);
    scu.addPresentationContext(sopClass, syntaxes);
  }
  progress.setBusy("C-STORE to " + nodeName(node));
  scu.connect();
  for (std::size_t i = 0; i < outgoing.size(); ++i) {
    if (progress.isCanceled()) {
      scu.abort();
      throw Canceled();
    }
    const Outgoing& o = outgoing[i];
    Uint16 status = 0;
    const OFCondition cond = scu.sendSTORERequest(0, o.file.c_str(), nullptr, status);
    if (cond == DIMSE_NOVALIDPRESENTATIONCONTEXTID) {
      fail(o.file + ": " + nodeName(node) + " does not accept " +
           dcmFindNameOfUID(o.sopClass.c_str(), o.sopClass.c_str()) + " in " +
           dcmFindNameOfUID(o.transferSyntax.c_str(), o.transferSyntax.c_str()));
    } else if (cond.bad() && !scu.isConnected()) {
      scu.check(cond, "C-STORE after " + std::to_string(result.sent) + " of " +
                          std::to_string(outgoing.size()) + " instances");
    } else if (cond.bad()) {
      scu.abort();
      scu.check(cond, "C-STORE of " + o.file + " after " + std::to_string(result.sent) + " of " +
                          std::to_string(outgoing.size()) + " instances");
    } else if (status == STATUS_Success || (status & 0xF000) == 0xB000) {
      ++result.sent;
    } else {
      fail(o.file + ": refused by " + nodeName(node) + ": " + DU_cstoreStatusString(status) +
           " (status " + hexStatus(status) + ")");
    }
    progress.setMessage("C-STORE: " + std::to_string(i + 1) + " of " +
                        std::to_string(outgoing.size()) + " instances");
    progress.setFraction(static_cast<double>(i + 1) / static_cast<double>(outgoing.size()));
  }
  scu.release();
  return result;
}

}  // namespace viren::dicomnet
