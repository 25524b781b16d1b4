#pragma once
/// \file DimseInternal.h
/// What the Dimse*.cpp files share: DCMTK's one-time set-up, the checks of a node and of the
/// local AE, an SCU (DcmSCU) configured with the timeouts whose failures become DimseErrors
/// that say what happened, the presentation contexts, and the writing of a received instance.

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmnet/dcmlayer.h>
#include <dcmtk/dcmnet/scu.h>

#include <string>
#include <utility>
#include <vector>

#include "viren/dicomnet/Dimse.h"

class DcmDataset;

namespace viren::dicomnet::detail {

/// DCMTK's logger to warnings (dcmnet's own error lines off: DimseError says it), the data
/// dictionary checked. Once per process; throws DimseError when the dictionary is missing.
void initDcmtk();

/// Throws DimseError for an empty or too long AE title (1 to 16 characters, no backslash, not
/// only spaces), an empty host or a port outside 1..65535.
void checkNode(const PacsNode& node);
void checkAet(const std::string& aet, const std::string& what);
void checkLocal(const LocalAe& local);

/// "AET at HOST:PORT".
std::string nodeName(const PacsNode& node);

/// The message of a failed network step: connection refused or impossible, no answer within
/// the timeout, the connection dropped, a refused association (with the reason the node gave).
/// `afterRequest`: the association was accepted and a request sent (an abort then usually means
/// the node does not allow the calling AE title that operation).
std::string describe(const OFCondition& cond, const PacsNode& node, const LocalAe& local,
                     const NetOptions& options, bool afterRequest);

/// Plain TCP connections with Nagle's algorithm off (TCP_NODELAY; Debian's DCMTK leaves it
/// on). DCMTK writes a PDU's header and body separately: with Nagle on, the body waits for the
/// peer's delayed ACK of the header, about 40 ms per message, so a C-GET answering each
/// instance with a C-STORE response took 43 ms more per instance. Reads acknowledge at once
/// (TCP_QUICKACK), for a peer that leaves Nagle on (Orthanc sending a C-MOVE's instances).
/// Installed as the
/// association's "secure" transport layer, which is what DCMTK lets one replace; the
/// connection stays plain TCP, no TLS.
class NoDelayLayer : public DcmTransportLayer {
 public:
  DcmTransportConnection* createConnection(DcmNativeSocketType openSocket,
                                           OFBool useSecureLayer) override;
};

/// A DcmSCU set up for `node` from `local` with the timeouts (connect and association:
/// connectTimeoutSeconds; each DIMSE message: dimseTimeoutSeconds, non-blocking).
class Scu : public DcmSCU {
 public:
  Scu(const PacsNode& node, const LocalAe& local, const NetOptions& options);
  /// initNetwork + negotiateAssociation; throws DimseError that says why it failed.
  void connect();
  /// Throws DimseError for a failed step (`what`: "C-FIND", ...) from its condition.
  void check(const OFCondition& cond, const std::string& what) const;
  /// The accepted presentation context for `abstractSyntax`, or DimseError naming `what`.
  T_ASC_PresentationContextID contextFor(const std::string& abstractSyntax,
                                         const std::string& what);
  /// Releases the association (abort when the release fails).
  void release();
  void abort();
  const PacsNode& node() const { return node_; }
  const LocalAe& local() const { return local_; }
  const NetOptions& options() const { return options_; }

 protected:
  PacsNode node_;
  LocalAe local_;
  NetOptions options_;
  NoDelayLayer layer_;
};

/// The transfer syntaxes the C-MOVE storage SCP accepts, the compressed ones first (what the
/// node sends is taken as stored, without transcoding).
std::vector<std::string> acceptedTransferSyntaxes();
/// Storage SOP classes for C-GET's role-selected contexts: the common ones first (CT, MR,
/// Secondary Capture, Encapsulated PDF, ...), then DCMTK's storescu list, then all the others
/// DCMTK knows, `count` at most.
std::vector<std::string> storageSopClasses(std::size_t count);

/// The role-selected storage contexts of a C-GET (127 at most besides the C-GET one): for the
/// common image classes one context of the uncompressed syntaxes and one per compressed syntax
/// (the node sends each instance as stored, never needing a transcoder it may lack), for the
/// other storage classes one uncompressed context each.
std::vector<std::pair<std::string, std::vector<std::string>>> getStorageContexts();

/// Writes a received instance as `<outDir>/<SOP Instance UID>.dcm` (a temporary file renamed;
/// the transfer syntax as received). Returns the path; throws IoError when it cannot.
std::string writeInstance(DcmDataset& dataset, const std::string& outDir);
/// Creates `outDir` when absent; throws DimseError when it cannot or it is not a folder.
void prepareOutDir(const std::string& outDir);

/// The C-GET/C-MOVE identifier of a study or one of its series (Study Root).
void fillRetrieveKeys(DcmDataset& keys, const std::string& studyUid, const std::string& seriesUid);

/// A DIMSE status as "0xA700".
std::string hexStatus(unsigned status);

}  // namespace viren::dicomnet::detail
