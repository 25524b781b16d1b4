/// \file DimseRetrieve.cpp
/// C-GET (the instances come back on the same association) and C-MOVE to a storage SCP this
/// call runs on LocalAe::port for its duration (Dimse.h).

#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmnet/assoc.h>
#include <dcmtk/dcmnet/dimse.h>
#include <dcmtk/dcmnet/diutil.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <memory>
#include <mutex>
#include <thread>

#include "DimseInternal.h"

namespace viren::dicomnet {

using namespace detail;

namespace {

// What a retrieve counts, shared by the SCU's responses and the instances that arrive (on the
// same association for C-GET, on the storage SCP's thread for C-MOVE).
struct RetrieveState {
  explicit RetrieveState(const Progress::Range& p, std::string dir)
      : progress(p), outDir(std::move(dir)) {}
  const Progress::Range& progress;
  const std::string outDir;
  std::mutex mutex;
  std::vector<std::string> files;
  std::string writeError;        // the first instance that could not be written
  std::atomic<int> expected{0};  // completed + failed + warning + remaining of the last response
  std::atomic<int> received{0};

  // Writes one instance; false when it could not (writeError says why).
  bool store(DcmDataset& ds, const std::string& what) {
    try {
      const std::string file = writeInstance(ds, outDir);
      std::lock_guard<std::mutex> lock(mutex);
      files.push_back(file);
    } catch (const Error& e) {
      std::lock_guard<std::mutex> lock(mutex);
      if (writeError.empty()) writeError = e.what();
      return false;
    }
    const int n = ++received;
    const int total = expected.load();
    progress.setMessage(what + ": " + std::to_string(n) +
                        (total > 0 ? " of " + std::to_string(total) : std::string()) +
                        " instances");
    if (total > 0) progress.setFraction(std::min(1.0, static_cast<double>(n) / total));
    return true;
  }

  void count(const RetrieveResponse& r) {
    const int total = r.m_numberOfCompletedSubops + r.m_numberOfFailedSubops +
                      r.m_numberOfWarningSubops + r.m_numberOfRemainingSubops;
    if (total > 0) expected = total;
  }

  std::string error() {
    std::lock_guard<std::mutex> lock(mutex);
    return writeError;
  }
};

std::string scope(const std::string& studyUid, const std::string& seriesUid) {
  return seriesUid.empty() ? "study " + studyUid : "series " + seriesUid;
}

RetrieveResult finish(RetrieveState& state, const RetrieveResponse* last, Uint16 finalStatus,
                      const PacsNode& node, const std::string& what, const std::string& scope) {
  RetrieveResult r;
  {
    std::lock_guard<std::mutex> lock(state.mutex);
    r.files = state.files;
  }
  r.completed = static_cast<int>(r.files.size());
  if (last) {
    r.failed = last->m_numberOfFailedSubops;
    r.warning = last->m_numberOfWarningSubops;
  }
  const bool okStatus = finalStatus == STATUS_Success || (finalStatus & 0xF000) == 0xB000;
  if (!okStatus && r.completed == 0)
    throw DimseError(
        what + " of " + scope + " refused by " + nodeName(node) + ": " +
        (what == "C-GET" ? DU_cgetStatusString(finalStatus) : DU_cmoveStatusString(finalStatus)) +
        " (status " + hexStatus(finalStatus) + "); does the node have it?");
  if (!okStatus && r.failed == 0) r.failed = std::max(0, state.expected.load() - r.completed);
  state.progress.setFraction(1);
  return r;
}

// The last response's counts, copied (DcmSCU deletes its responses).
struct LastResponse : RetrieveResponse {
  void copy(const RetrieveResponse& r) {
    m_status = r.m_status;
    m_numberOfRemainingSubops = r.m_numberOfRemainingSubops;
    m_numberOfCompletedSubops = r.m_numberOfCompletedSubops;
    m_numberOfFailedSubops = r.m_numberOfFailedSubops;
    m_numberOfWarningSubops = r.m_numberOfWarningSubops;
    seen = true;
  }
  bool seen = false;
};

class GetScu : public Scu {
 public:
  GetScu(const PacsNode& node, const LocalAe& local, const NetOptions& options,
         RetrieveState& state)
      : Scu(node, local, options), state_(state) {}

  LastResponse last;
  bool canceled = false;
  bool writeFailed = false;

 protected:
  OFCondition handleSTORERequest(const T_ASC_PresentationContextID, DcmDataset* incoming,
                                 OFBool& continueSession, Uint16& status) override {
    std::unique_ptr<DcmDataset> ds(incoming);
    if (!ds) return DIMSE_NULLKEY;
    if (state_.store(*ds, "C-GET")) {
      status = STATUS_Success;
    } else {
      status = STATUS_STORE_Refused_OutOfResources;
      writeFailed = true;
      continueSession = OFFalse;
    }
    if (state_.progress.isCanceled()) {
      canceled = true;
      continueSession = OFFalse;
    }
    return EC_Normal;
  }

  OFCondition handleCGETResponse(const T_ASC_PresentationContextID presID,
                                 RetrieveResponse* response, OFBool& continueSession) override {
    if (response) {
      last.copy(*response);
      state_.count(*response);
    }
    return DcmSCU::handleCGETResponse(presID, response, continueSession);
  }

 private:
  RetrieveState& state_;
};

// The storage SCP of a C-MOVE: listens on the local port from construction (DimseError when it
// cannot), accepts associations called local.aet with any storage SOP class, writes each
// instance, and stops (aborting an association still open) when told to.
class StoreReceiver {
 public:
  StoreReceiver(const LocalAe& local, const NetOptions& options, RetrieveState& state)
      : local_(local), options_(options), state_(state) {
    const OFCondition cond =
        ASC_initializeNetwork(NET_ACCEPTOR, local.port, options.connectTimeoutSeconds, &net_);
    if (cond.bad()) {
      const std::string text = cond.text();
      if (text.find("in use") != std::string::npos)
        throw DimseError("the port " + std::to_string(local.port) +
                         " for the C-MOVE storage SCP is in use (another program listens on "
                         "it); choose another local port");
      throw DimseError("the C-MOVE storage SCP cannot listen on port " +
                       std::to_string(local.port) + ": " + text);
    }
    ASC_setTransportLayer(net_, &layer_, OFFalse);
    for (const std::string& uid : storageSopClasses(1000)) abstract_.push_back(uid);
    abstract_.push_back(UID_VerificationSOPClass);
    transfer_ = acceptedTransferSyntaxes();
    thread_ = std::thread([this] { run(); });
  }

  ~StoreReceiver() {
    stop();
    ASC_dropNetwork(&net_);
  }

  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }

  std::string refusedCaller() {
    std::lock_guard<std::mutex> lock(mutex_);
    return refused_;
  }

 private:
  void run() {
    while (!stop_) {
      // Polled, so that stop() ends the wait at once.
      if (!ASC_associationWaiting(net_, 0)) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
        continue;
      }
      T_ASC_Association* assoc = nullptr;
      const OFCondition cond = ASC_receiveAssociation(
          net_, &assoc, ASC_DEFAULTMAXPDU * 4, nullptr, nullptr,
          OFTrue /* NoDelayLayer's plain TCP */, DUL_NOBLOCK, options_.connectTimeoutSeconds);
      if (cond.good()) handle(assoc);
      if (assoc) {
        ASC_dropSCPAssociation(assoc);
        ASC_destroyAssociation(&assoc);
      }
    }
  }

  void handle(T_ASC_Association* assoc) {
    if (local_.aet != assoc->params->DULparams.calledAPTitle) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        refused_ = assoc->params->DULparams.callingAPTitle;
      }
      T_ASC_RejectParameters rej = {ASC_RESULT_REJECTEDPERMANENT, ASC_SOURCE_SERVICEUSER,
                                    ASC_REASON_SU_CALLEDAETITLENOTRECOGNIZED};
      ASC_rejectAssociation(assoc, &rej);
      return;
    }
    std::vector<const char*> abstract, transfer;
    for (const auto& s : abstract_) abstract.push_back(s.c_str());
    for (const auto& s : transfer_) transfer.push_back(s.c_str());
    ASC_acceptContextsWithPreferredTransferSyntaxes(
        assoc->params, abstract.data(), static_cast<int>(abstract.size()), transfer.data(),
        static_cast<int>(transfer.size()));
    if (ASC_acknowledgeAssociation(assoc).bad()) return;
    serve(assoc);
  }

  void serve(T_ASC_Association* assoc) {
    int idle = 0;
    while (true) {
      T_DIMSE_Message msg;
      T_ASC_PresentationContextID presID = 0;
      const OFCondition cond =
          DIMSE_receiveCommand(assoc, DIMSE_NONBLOCKING, 1, &presID, &msg, nullptr);
      if (cond == DIMSE_NODATAAVAILABLE) {
        if (stop_ || ++idle >= options_.dimseTimeoutSeconds) {
          ASC_abortAssociation(assoc);
          return;
        }
        continue;
      }
      idle = 0;
      if (cond == DUL_PEERREQUESTEDRELEASE) {
        ASC_acknowledgeRelease(assoc);
        return;
      }
      if (cond.bad()) {
        if (cond != DUL_PEERABORTEDASSOCIATION) ASC_abortAssociation(assoc);
        return;
      }
      if (msg.CommandField == DIMSE_C_ECHO_RQ) {
        DIMSE_sendEchoResponse(assoc, presID, &msg.msg.CEchoRQ, STATUS_Success, nullptr);
      } else if (msg.CommandField == DIMSE_C_STORE_RQ) {
        if (!store(assoc, presID, msg.msg.CStoreRQ)) {
          ASC_abortAssociation(assoc);
          return;
        }
      } else {
        ASC_abortAssociation(assoc);
        return;
      }
    }
  }

  // Receives and writes one instance and answers it; false when the association must end.
  bool store(T_ASC_Association* assoc, T_ASC_PresentationContextID presID,
             const T_DIMSE_C_StoreRQ& request) {
    DcmDataset* received = nullptr;
    T_ASC_PresentationContextID dataID = presID;
    const OFCondition cond =
        DIMSE_receiveDataSetInMemory(assoc, DIMSE_NONBLOCKING, options_.dimseTimeoutSeconds,
                                     &dataID, &received, nullptr, nullptr);
    std::unique_ptr<DcmDataset> ds(received);
    if (cond.bad() || !ds) return false;
    const bool canceled = state_.progress.isCanceled();
    const bool written = !canceled && state_.store(*ds, "C-MOVE");
    T_DIMSE_C_StoreRSP rsp{};
    rsp.MessageIDBeingRespondedTo = request.MessageID;
    rsp.DimseStatus = written ? STATUS_Success : STATUS_STORE_Refused_OutOfResources;
    rsp.DataSetType = DIMSE_DATASET_NULL;
    OFStandard::strlcpy(rsp.AffectedSOPClassUID, request.AffectedSOPClassUID,
                        sizeof rsp.AffectedSOPClassUID);
    OFStandard::strlcpy(rsp.AffectedSOPInstanceUID, request.AffectedSOPInstanceUID,
                        sizeof rsp.AffectedSOPInstanceUID);
    rsp.opts = O_STORE_AFFECTEDSOPCLASSUID | O_STORE_AFFECTEDSOPINSTANCEUID;
    if (DIMSE_sendStoreResponse(assoc, presID, &request, &rsp, nullptr).bad()) return false;
    return written;
  }

  LocalAe local_;
  NetOptions options_;
  RetrieveState& state_;
  T_ASC_Network* net_ = nullptr;
  NoDelayLayer layer_;
  std::vector<std::string> abstract_, transfer_;
  std::atomic<bool> stop_{false};
  std::mutex mutex_;
  std::string refused_;
  std::thread thread_;
};

class MoveScu : public Scu {
 public:
  MoveScu(const PacsNode& node, const LocalAe& local, const NetOptions& options,
          RetrieveState& state)
      : Scu(node, local, options), state_(state) {}

  LastResponse last;
  bool canceled = false;

 protected:
  OFCondition handleMOVEResponse(const T_ASC_PresentationContextID presID,
                                 RetrieveResponse* response, OFBool& waitForNextResponse) override {
    if (response) {
      last.copy(*response);
      state_.count(*response);
      if (DICOM_PENDING_STATUS(response->m_status) && state_.progress.isCanceled()) {
        sendCANCELRequest(presID);
        canceled = true;
        waitForNextResponse = OFFalse;
        return EC_Normal;
      }
    }
    return DcmSCU::handleMOVEResponse(presID, response, waitForNextResponse);
  }

 private:
  RetrieveState& state_;
};

void addQueryRetrieveContext(Scu& scu, const char* model) {
  OFList<OFString> syntaxes;
  syntaxes.push_back(UID_LittleEndianExplicitTransferSyntax);
  syntaxes.push_back(UID_LittleEndianImplicitTransferSyntax);
  scu.addPresentationContext(model, syntaxes);
}

}  // namespace

RetrieveResult get(const PacsNode& node, const LocalAe& local, const std::string& studyUid,
                   const std::string& seriesUid, const std::string& outDir,
                   const Progress::Range& progress, const NetOptions& options) {
  DcmDataset keys;
  fillRetrieveKeys(keys, studyUid, seriesUid);
  RetrieveState state(progress, outDir);
  GetScu scu(node, local, options, state);
  prepareOutDir(outDir);
  addQueryRetrieveContext(scu, UID_GETStudyRootQueryRetrieveInformationModel);
  // The instances come back as C-STORE requests on this association: storage contexts with
  // the SCP role for this side.
  for (const auto& [sop, syntaxes] : getStorageContexts()) {
    OFList<OFString> list;
    for (const std::string& ts : syntaxes) list.push_back(ts.c_str());
    scu.addPresentationContext(sop, list, ASC_SC_ROLE_SCUSCP);
  }
  progress.setBusy("C-GET of " + scope(studyUid, seriesUid) + " from " + nodeName(node));
  scu.connect();
  const T_ASC_PresentationContextID id =
      scu.contextFor(UID_GETStudyRootQueryRetrieveInformationModel, "Study Root C-GET");
  const OFCondition cond = scu.sendCGETRequest(id, &keys, nullptr);
  if (scu.canceled) {
    scu.sendCANCELRequest(id);
    scu.abort();
    throw Canceled();
  }
  if (scu.writeFailed) {
    scu.abort();
    throw IoError("C-GET stopped: " + state.error());
  }
  if (cond.bad()) {
    scu.abort();
    scu.check(cond, "C-GET of " + scope(studyUid, seriesUid) + " after " +
                        std::to_string(state.received.load()) + " instances");
  }
  scu.release();
  return finish(state, scu.last.seen ? &scu.last : nullptr, scu.last.m_status, node, "C-GET",
                scope(studyUid, seriesUid));
}

RetrieveResult move(const PacsNode& node, const LocalAe& local, const std::string& studyUid,
                    const std::string& seriesUid, const std::string& outDir,
                    const Progress::Range& progress, const NetOptions& options) {
  DcmDataset keys;
  fillRetrieveKeys(keys, studyUid, seriesUid);
  checkLocal(local);
  RetrieveState state(progress, outDir);
  MoveScu scu(node, local, options, state);
  prepareOutDir(outDir);
  addQueryRetrieveContext(scu, UID_MOVEStudyRootQueryRetrieveInformationModel);
  StoreReceiver receiver(local, options, state);
  progress.setBusy("C-MOVE of " + scope(studyUid, seriesUid) + " from " + nodeName(node) + " to " +
                   local.aet + " on port " + std::to_string(local.port));
  scu.connect();
  const T_ASC_PresentationContextID id =
      scu.contextFor(UID_MOVEStudyRootQueryRetrieveInformationModel, "Study Root C-MOVE");
  const OFCondition cond = scu.sendMOVERequest(id, local.aet, &keys, nullptr);
  receiver.stop();
  if (scu.canceled || (progress.isCanceled() && cond.good())) {
    scu.abort();
    throw Canceled();
  }
  if (cond.bad()) {
    scu.abort();
    scu.check(cond, "C-MOVE of " + scope(studyUid, seriesUid) + " after " +
                        std::to_string(state.received.load()) + " instances");
  }
  scu.release();
  if (const std::string error = state.error(); !error.empty() && state.received == 0)
    throw IoError("C-MOVE: " + error);
  // Nothing arrived and the node says it failed: a refused destination (0xA801), or a node
  // that could not reach it (Orthanc answers 0xC000 when nothing listens where it knows VIREN).
  const Uint16 status = scu.last.m_status;
  if (scu.last.seen && status != STATUS_Success && (status & 0xF000) != 0xB000 &&
      state.received == 0) {
    const std::string refused = receiver.refusedCaller();
    throw DimseError("C-MOVE of " + scope(studyUid, seriesUid) + " refused by " + nodeName(node) +
                     ": " + DU_cmoveStatusString(status) + " (status " + hexStatus(status) +
                     "); the node must have it and know the destination " + local.aet +
                     " at this host, port " + std::to_string(local.port) +
                     (refused.empty()
                          ? std::string()
                          : " (an association to another AE title came from " + refused + ")"));
  }
  return finish(state, scu.last.seen ? &scu.last : nullptr, scu.last.m_status, node, "C-MOVE",
                scope(studyUid, seriesUid));
}

}  // namespace viren::dicomnet
