/// \file DimseCommon.cpp
/// DCMTK's set-up, the checks of nodes and AE titles, the SCU with its timeouts and the
/// messages of failed network steps (DimseInternal.h); C-ECHO and collectDicomFiles (Dimse.h).

#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcdict.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmnet/assoc.h>
#include <dcmtk/dcmnet/dcmtrans.h>
#include <dcmtk/dcmnet/diutil.h>
#include <dcmtk/oflog/oflog.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>

#include "DimseInternal.h"
#include "FileWalk.h"
#include "viren/core/AtomicFile.h"

namespace viren::dicomnet {

namespace detail {

void initDcmtk() {
  static std::once_flag once;
  std::call_once(once, [] {
    // Warnings and errors on stderr, nothing below; dcmnet's own error lines say what the
    // DimseError says already.
    OFLog::configure(OFLogger::WARN_LOG_LEVEL);
    OFLog::getLogger("dcmtk.dcmnet").setLogLevel(OFLogger::FATAL_LOG_LEVEL);
  });
  if (!dcmDataDict.isDictionaryLoaded())
    throw DimseError(
        "DCMTK's DICOM data dictionary is not loaded (DCMDICTPATH, package libdcmtk17)");
}

void checkAet(const std::string& aet, const std::string& what) {
  if (aet.empty()) throw DimseError(what + " must not be empty");
  if (aet.size() > 16) throw DimseError(what + " '" + aet + "' is longer than 16 characters");
  if (aet.find_first_not_of(' ') == std::string::npos)
    throw DimseError(what + " must not be only spaces");
  for (const char c : aet)
    if (c == '\\' || static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) > 0x7E)
      throw DimseError(what + " '" + aet +
                       "' may hold printable ASCII characters only, without backslash");
}

void checkNode(const PacsNode& node) {
  checkAet(node.calledAet, "the called AE title");
  if (node.host.empty()) throw DimseError("the host of the node must not be empty");
  if (node.host.size() > 56) throw DimseError("the host name '" + node.host + "' is too long");
  if (node.port < 1 || node.port > 65535)
    throw DimseError("the port " + std::to_string(node.port) + " is not in 1..65535");
}

void checkLocal(const LocalAe& local) {
  checkAet(local.aet, "the calling AE title");
  if (local.port < 1 || local.port > 65535)
    throw DimseError("the local port " + std::to_string(local.port) + " is not in 1..65535");
}

std::string nodeName(const PacsNode& node) {
  return node.calledAet + " at " + node.host + ":" + std::to_string(node.port);
}

namespace {

std::string rejectText(const T_ASC_RejectParameters& rej, const LocalAe& local,
                       const PacsNode& node) {
  std::string reason;
  switch (rej.reason) {
    case ASC_REASON_SU_CALLEDAETITLENOTRECOGNIZED:
      reason = "called AE title " + node.calledAet + " not recognized";
      break;
    case ASC_REASON_SU_CALLINGAETITLENOTRECOGNIZED:
      reason = "calling AE title " + local.aet + " not recognized";
      break;
    case ASC_REASON_SU_APPCONTEXTNAMENOTSUPPORTED:
      reason = "application context not supported";
      break;
    case ASC_REASON_SP_ACSE_PROTOCOLVERSIONNOTSUPPORTED:
      reason = "protocol version not supported";
      break;
    case ASC_REASON_SP_PRES_TEMPORARYCONGESTION:
      reason = "temporary congestion";
      break;
    case ASC_REASON_SP_PRES_LOCALLIMITEXCEEDED:
      reason = "local limit exceeded (too many associations)";
      break;
    default:
      reason = "no reason given";
  }
  return reason + (rej.result == ASC_RESULT_REJECTEDTRANSIENT ? " (transient)" : "");
}

// DcmSCU keeps the reject parameters to itself: a second association request with the same AE
// titles (Verification only) reads the reason the node gives.
std::string probeRejectReason(const PacsNode& node, const LocalAe& local,
                              const NetOptions& options) {
  T_ASC_Network* net = nullptr;
  if (ASC_initializeNetwork(NET_REQUESTOR, 0, options.connectTimeoutSeconds, &net).bad())
    return "no reason known";
  T_ASC_Parameters* params = nullptr;
  std::string reason = "no reason known";
  if (ASC_createAssociationParameters(&params, ASC_DEFAULTMAXPDU).good()) {
    ASC_setAPTitles(params, local.aet.c_str(), node.calledAet.c_str(), nullptr);
    const std::string peer = node.host + ":" + std::to_string(node.port);
    ASC_setPresentationAddresses(params, OFStandard::getHostName().c_str(), peer.c_str());
    const char* syntaxes[] = {UID_LittleEndianExplicitTransferSyntax,
                              UID_LittleEndianImplicitTransferSyntax};
    ASC_addPresentationContext(params, 1, UID_VerificationSOPClass, syntaxes, 2);
    T_ASC_Association* assoc = nullptr;
    const OFCondition cond = ASC_requestAssociation(net, params, &assoc);
    if (cond == DUL_ASSOCIATIONREJECTED) {
      T_ASC_RejectParameters rej;
      ASC_getRejectParameters(params, &rej);
      reason = rejectText(rej, local, node);
    } else if (cond.good()) {
      ASC_releaseAssociation(assoc);
    }
    ASC_destroyAssociationParameters(&params);
    if (assoc) {
      assoc->params = nullptr;
      ASC_destroyAssociation(&assoc);
    }
  }
  ASC_dropNetwork(&net);
  return reason;
}

bool contains(const std::string& text, const char* part) {
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return lower.find(part) != std::string::npos;
}

}  // namespace

std::string describe(const OFCondition& cond, const PacsNode& node, const LocalAe& local,
                     const NetOptions& options, bool afterRequest) {
  const std::string address = node.host + ":" + std::to_string(node.port);
  const std::string text = cond.text();
  if (cond == DUL_ASSOCIATIONREJECTED)
    return "association rejected by " + node.calledAet + " at " + address + ": " +
           probeRejectReason(node, local, options);
  if (cond == DUL_READTIMEOUT || cond == DIMSE_NODATAAVAILABLE)
    return "no answer from " + nodeName(node) + " within " +
           std::to_string(cond == DUL_READTIMEOUT ? options.connectTimeoutSeconds
                                                  : options.dimseTimeoutSeconds) +
           " s";
  if (cond == DUL_PEERABORTEDASSOCIATION)
    return afterRequest ? "connection dropped: " + nodeName(node) +
                              " aborted the association (a node does so when it does not know "
                              "or allow the calling AE title " +
                              local.aet + ")"
                        : "connection dropped: " + nodeName(node) +
                              " closed the connection without answering the association request";
  if (cond == DUL_NETWORKCLOSED || cond == DUL_PEERREQUESTEDRELEASE ||
      contains(text, "connection reset") || contains(text, "broken pipe") ||
      contains(text, "closed"))
    return "connection dropped by " + nodeName(node);
  if (cond == NET_EC_NoAcceptablePresentationContexts)
    return nodeName(node) + " accepted none of the proposed presentation contexts";
  if (contains(text, "refused")) return "cannot connect to " + address + " (connection refused)";
  if (contains(text, "timed out") || contains(text, "timeout"))
    return "cannot connect to " + address + " (no answer within " +
           std::to_string(options.connectTimeoutSeconds) + " s)";
  if (contains(text, "unknown host") || contains(text, "name or service") ||
      contains(text, "no address"))
    return "cannot connect to " + address + " (unknown host)";
  if (contains(text, "unreachable")) return "cannot connect to " + address + " (unreachable)";
  if (cond == DUL_REQUESTASSOCIATIONFAILED || contains(text, "tcp initialization"))
    return "cannot connect to " + address + " (" + text + ")";
  if (cond == DUL_ILLEGALPDU || cond == DUL_UNEXPECTEDPDU || cond == DUL_ILLEGALPDULENGTH ||
      contains(text, "pdu"))
    return nodeName(node) + " answered with something that is not DICOM (" + text + ")";
  return "network error with " + nodeName(node) + ": " + text;
}

namespace {

// Acknowledges what it reads at once (TCP_QUICKACK, reset by Linux after a while, so set
// before every read): a peer with Nagle's algorithm on then sends its next small write without
// waiting for our delayed ACK.
class NoDelayConnection : public DcmTCPConnection {
 public:
  using DcmTCPConnection::DcmTCPConnection;
  ssize_t read(void* buf, size_t nbyte) override {
    int one = 1;
    ::setsockopt(getSocket(), IPPROTO_TCP, TCP_QUICKACK, &one, sizeof one);
    return DcmTCPConnection::read(buf, nbyte);
  }
};

}  // namespace

DcmTransportConnection* NoDelayLayer::createConnection(DcmNativeSocketType openSocket, OFBool) {
  int one = 1;
  ::setsockopt(openSocket, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  return new NoDelayConnection(openSocket);
}

Scu::Scu(const PacsNode& node, const LocalAe& local, const NetOptions& options)
    : node_(node), local_(local), options_(options) {
  initDcmtk();
  checkNode(node_);
  checkAet(local_.aet, "the calling AE title");
  if (options_.connectTimeoutSeconds < 1 || options_.dimseTimeoutSeconds < 1)
    throw DimseError("timeouts must be at least 1 s");
  setAETitle(local_.aet);
  setPeerHostName(node_.host);
  setPeerPort(static_cast<Uint16>(node_.port));
  setPeerAETitle(node_.calledAet);
  setMaxReceivePDULength(ASC_DEFAULTMAXPDU * 4);
  // A global DCMTK setting (TCP connect); every call sets it to its own value.
  setConnectionTimeout(options_.connectTimeoutSeconds);
  setACSETimeout(static_cast<Uint32>(options_.connectTimeoutSeconds));
  setDIMSETimeout(static_cast<Uint32>(options_.dimseTimeoutSeconds));
  setDIMSEBlockingMode(DIMSE_NONBLOCKING);
  setProgressNotificationMode(OFFalse);
}

void Scu::connect() {
  OFCondition cond = initNetwork();
  if (cond.bad()) throw DimseError("cannot set up the network: " + std::string(cond.text()));
  cond = useSecureConnection(&layer_);
  if (cond.bad()) throw DimseError("cannot set up the network: " + std::string(cond.text()));
  cond = negotiateAssociation();
  if (cond.bad()) throw DimseError(describe(cond, node_, local_, options_, false));
}

void Scu::check(const OFCondition& cond, const std::string& what) const {
  if (cond.good()) return;
  throw DimseError(what + ": " + describe(cond, node_, local_, options_, true));
}

T_ASC_PresentationContextID Scu::contextFor(const std::string& abstractSyntax,
                                            const std::string& what) {
  const T_ASC_PresentationContextID id = findAnyPresentationContextID(abstractSyntax, "");
  if (id == 0)
    throw DimseError(nodeName(node_) + " does not offer " + what + " (" +
                     dcmFindNameOfUID(abstractSyntax.c_str(), abstractSyntax.c_str()) + ")");
  return id;
}

void Scu::release() {
  if (isConnected() && releaseAssociation().bad()) abortAssociation();
}

void Scu::abort() {
  if (isConnected()) abortAssociation();
}

std::vector<std::string> acceptedTransferSyntaxes() {
  const std::vector<std::string> uncompressed = {
      UID_LittleEndianExplicitTransferSyntax, UID_LittleEndianImplicitTransferSyntax,
      UID_DeflatedExplicitVRLittleEndianTransferSyntax, UID_BigEndianExplicitTransferSyntax};
  const std::vector<std::string> compressed = {
      UID_JPEG2000LosslessOnlyTransferSyntax, UID_JPEG2000TransferSyntax,
      UID_JPEGProcess14SV1TransferSyntax,     UID_JPEGProcess14TransferSyntax,
      UID_JPEGLSLosslessTransferSyntax,       UID_JPEGLSLossyTransferSyntax,
      UID_JPEGProcess1TransferSyntax,         UID_JPEGProcess2_4TransferSyntax,
      UID_RLELosslessTransferSyntax};
  std::vector<std::string> out = compressed;
  out.insert(out.end(), uncompressed.begin(), uncompressed.end());
  return out;
}

std::vector<std::string> storageSopClasses(std::size_t count) {
  std::vector<std::string> out = {UID_CTImageStorage,
                                  UID_EnhancedCTImageStorage,
                                  UID_MRImageStorage,
                                  UID_EnhancedMRImageStorage,
                                  UID_SecondaryCaptureImageStorage,
                                  UID_MultiframeGrayscaleByteSecondaryCaptureImageStorage,
                                  UID_MultiframeGrayscaleWordSecondaryCaptureImageStorage,
                                  UID_MultiframeTrueColorSecondaryCaptureImageStorage,
                                  UID_EncapsulatedPDFStorage,
                                  UID_EncapsulatedCDAStorage,
                                  UID_BasicTextSRStorage,
                                  UID_EnhancedSRStorage,
                                  UID_ComprehensiveSRStorage,
                                  UID_KeyObjectSelectionDocumentStorage,
                                  UID_GrayscaleSoftcopyPresentationStateStorage,
                                  UID_SegmentationStorage,
                                  UID_PositronEmissionTomographyImageStorage,
                                  UID_NuclearMedicineImageStorage,
                                  UID_UltrasoundImageStorage,
                                  UID_UltrasoundMultiframeImageStorage,
                                  UID_XRayAngiographicImageStorage,
                                  UID_ComputedRadiographyImageStorage,
                                  UID_DigitalXRayImageStorageForPresentation,
                                  UID_VLEndoscopicImageStorage,
                                  UID_RTStructureSetStorage,
                                  UID_RTDoseStorage,
                                  UID_RTPlanStorage,
                                  UID_RTImageStorage};
  auto add = [&](const char* const* list, int n) {
    for (int i = 0; i < n && out.size() < count; ++i)
      if (std::find(out.begin(), out.end(), list[i]) == out.end()) out.push_back(list[i]);
  };
  add(dcmLongSCUStorageSOPClassUIDs, numberOfDcmLongSCUStorageSOPClassUIDs);
  add(dcmAllStorageSOPClassUIDs, numberOfDcmAllStorageSOPClassUIDs);
  if (out.size() > count) out.resize(count);
  return out;
}

std::vector<std::pair<std::string, std::vector<std::string>>> getStorageContexts() {
  const std::vector<std::string> uncompressed = {UID_LittleEndianExplicitTransferSyntax,
                                                 UID_LittleEndianImplicitTransferSyntax};
  const char* compressed[] = {
      UID_JPEG2000LosslessOnlyTransferSyntax, UID_JPEG2000TransferSyntax,
      UID_JPEGProcess14SV1TransferSyntax,     UID_JPEGProcess1TransferSyntax,
      UID_JPEGLSLosslessTransferSyntax,       UID_RLELosslessTransferSyntax};
  const char* images[] = {UID_CTImageStorage,
                          UID_MRImageStorage,
                          UID_EnhancedCTImageStorage,
                          UID_EnhancedMRImageStorage,
                          UID_SecondaryCaptureImageStorage,
                          UID_UltrasoundImageStorage,
                          UID_UltrasoundMultiframeImageStorage,
                          UID_XRayAngiographicImageStorage,
                          UID_ComputedRadiographyImageStorage,
                          UID_DigitalXRayImageStorageForPresentation,
                          UID_PositronEmissionTomographyImageStorage,
                          UID_NuclearMedicineImageStorage};
  std::vector<std::pair<std::string, std::vector<std::string>>> out;
  for (const char* sop : images) {
    out.push_back({sop, uncompressed});
    for (const char* ts : compressed) out.push_back({sop, {ts}});
  }
  const std::size_t room = 127 - out.size();
  std::size_t added = 0;
  for (const std::string& sop : storageSopClasses(room + std::size(images))) {
    if (added == room) break;
    if (std::find(std::begin(images), std::end(images), sop) != std::end(images)) continue;
    out.push_back({sop, uncompressed});
    ++added;
  }
  return out;
}

void prepareOutDir(const std::string& outDir) {
  if (outDir.empty()) throw DimseError("no output folder given");
  std::error_code ec;
  std::filesystem::create_directories(outDir, ec);
  if (!std::filesystem::is_directory(outDir))
    throw DimseError("cannot create the output folder " + outDir +
                     (ec ? ": " + ec.message() : std::string(": not a folder")));
}

std::string writeInstance(DcmDataset& dataset, const std::string& outDir) {
  OFString uid;
  if (dataset.findAndGetOFString(DCM_SOPInstanceUID, uid).bad() || uid.empty())
    throw IoError("received an instance without SOP Instance UID");
  std::string name(uid);
  // A UID is digits and dots; anything else must not reach a path.
  for (char& c : name)
    if (!std::isdigit(static_cast<unsigned char>(c)) && c != '.') c = '_';
  if (name.find_first_not_of('.') == std::string::npos) name = "_" + name;
  const std::string target = outDir + "/" + name + ".dcm";
  E_TransferSyntax xfer = dataset.getOriginalXfer();
  if (xfer == EXS_Unknown) xfer = EXS_LittleEndianExplicit;
  writeThroughTemporary(target, "DICOM instance", [&](const std::string& temp) {
    // The file format borrows the dataset (no copy) and gives it back before it goes.
    DcmFileFormat file(&dataset, OFFalse);
    const OFCondition cond = file.saveFile(temp.c_str(), xfer);
    file.getAndRemoveDataset();
    return cond.good();
  });
  return target;
}

void fillRetrieveKeys(DcmDataset& keys, const std::string& studyUid, const std::string& seriesUid) {
  if (studyUid.empty()) throw DimseError("no Study Instance UID given");
  keys.putAndInsertString(DCM_QueryRetrieveLevel, seriesUid.empty() ? "STUDY" : "SERIES");
  keys.putAndInsertString(DCM_StudyInstanceUID, studyUid.c_str());
  if (!seriesUid.empty()) keys.putAndInsertString(DCM_SeriesInstanceUID, seriesUid.c_str());
}

std::string hexStatus(unsigned status) {
  char hex[8];
  std::snprintf(hex, sizeof hex, "%04X", status & 0xFFFFu);
  return std::string("0x") + hex;
}

}  // namespace detail

using namespace detail;

void echo(const PacsNode& node, const LocalAe& local, const NetOptions& options) {
  Scu scu(node, local, options);
  OFList<OFString> syntaxes;
  syntaxes.push_back(UID_LittleEndianExplicitTransferSyntax);
  syntaxes.push_back(UID_LittleEndianImplicitTransferSyntax);
  scu.addPresentationContext(UID_VerificationSOPClass, syntaxes);
  scu.connect();
  const OFCondition cond = scu.sendECHORequest(0);
  if (cond.bad()) {
    scu.abort();
    scu.check(cond, "C-ECHO");
  }
  scu.release();
}

namespace {

// DICOM by content: "DICM" at byte 128, or a data set without preamble that DCMTK reads with
// a SOP Class UID in it.
bool isDicomFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  char head[132];
  if (!in.read(head, sizeof head)) return false;
  if (std::string_view(head + 128, 4) == "DICM") return true;
  DcmFileFormat file;
  if (file.loadFile(p.c_str(), EXS_Unknown, EGL_noChange, 256, ERM_autoDetect).bad()) return false;
  OFString sopClass;
  return file.getDataset()->findAndGetOFString(DCM_SOPClassUID, sopClass).good() &&
         !sopClass.empty();
}

}  // namespace

std::vector<std::string> collectDicomFiles(const std::vector<std::string>& paths) {
  initDcmtk();
  std::vector<std::string> out;
  for (const std::string& path : paths) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(status)) throw DimseError("no such file or folder: " + path);
    if (std::filesystem::is_directory(status)) {
      for (const std::string& file : regularFilesUnder(path, true, ec))
        if (isDicomFile(file)) out.push_back(file);
      if (ec) throw DimseError("cannot read the folder " + path + ": " + ec.message());
    } else if (isDicomFile(path)) {
      out.push_back(path);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace viren::dicomnet
