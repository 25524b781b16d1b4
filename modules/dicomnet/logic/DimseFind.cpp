/// \file DimseFind.cpp
/// C-FIND, Study Root, at study and series level (Dimse.h).

#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmnet/diutil.h>

#include <cctype>

#include "DimseInternal.h"

namespace viren::dicomnet {

using namespace detail;

namespace {

struct Key {
  DcmTagKey tag;
  const char* keyword;
};

const Key kStudyKeys[] = {{DCM_PatientName, "PatientName"},
                          {DCM_PatientID, "PatientID"},
                          {DCM_PatientBirthDate, "PatientBirthDate"},
                          {DCM_PatientSex, "PatientSex"},
                          {DCM_StudyInstanceUID, "StudyInstanceUID"},
                          {DCM_StudyDate, "StudyDate"},
                          {DCM_StudyTime, "StudyTime"},
                          {DCM_StudyDescription, "StudyDescription"},
                          {DCM_AccessionNumber, "AccessionNumber"},
                          {DCM_ModalitiesInStudy, "ModalitiesInStudy"},
                          {DCM_NumberOfStudyRelatedSeries, "NumberOfStudyRelatedSeries"},
                          {DCM_NumberOfStudyRelatedInstances, "NumberOfStudyRelatedInstances"}};

const Key kSeriesKeys[] = {{DCM_SeriesInstanceUID, "SeriesInstanceUID"},
                           {DCM_SeriesNumber, "SeriesNumber"},
                           {DCM_SeriesDescription, "SeriesDescription"},
                           {DCM_Modality, "Modality"},
                           {DCM_NumberOfSeriesRelatedInstances, "NumberOfSeriesRelatedInstances"}};

bool isDate(const std::string& s) {
  if (s.size() != 8) return false;
  for (const char c : s)
    if (!std::isdigit(static_cast<unsigned char>(c))) return false;
  const int month = std::stoi(s.substr(4, 2)), day = std::stoi(s.substr(6, 2));
  return month >= 1 && month <= 12 && day >= 1 && day <= 31;
}

bool isAscii(const std::string& s) {
  for (const char c : s)
    if (static_cast<unsigned char>(c) > 0x7E) return false;
  return true;
}

std::string trim(const OFString& value) {
  const auto b = value.find_first_not_of(" \t\r\n");
  if (b == OFString_npos) return {};
  const auto e = value.find_last_not_of(" \t\r\n");
  return std::string(value.substr(b, e - b + 1));
}

// The DICOM date range of a query: "FROM-TO", "FROM-", "-TO", "DATE", or empty.
std::string dateRange(const FindQuery& q) {
  for (const std::string* d : {&q.studyDateFrom, &q.studyDateTo})
    if (!d->empty() && !isDate(*d))
      throw DimseError("the study date '" + *d + "' is not a date YYYYMMDD");
  if (!q.studyDateFrom.empty() && !q.studyDateTo.empty() && q.studyDateFrom > q.studyDateTo)
    throw DimseError("the study date range " + q.studyDateFrom + "-" + q.studyDateTo +
                     " ends before it begins");
  if (q.studyDateFrom.empty() && q.studyDateTo.empty()) return {};
  if (q.studyDateFrom == q.studyDateTo) return q.studyDateFrom;
  return q.studyDateFrom + "-" + q.studyDateTo;
}

class FindScu : public Scu {
 public:
  FindScu(const PacsNode& node, const LocalAe& local, const NetOptions& options,
          const Progress::Range* progress, QueryLevel level)
      : Scu(node, local, options), progress_(progress), level_(level) {}

  std::vector<FindMatch> matches;
  Uint16 finalStatus = STATUS_Success;
  bool canceled = false;

 protected:
  OFCondition handleFINDResponse(const T_ASC_PresentationContextID presID, QRResponse* response,
                                 OFBool& waitForNextResponse) override {
    if (response && response->m_dataset && DICOM_PENDING_STATUS(response->m_status))
      matches.push_back(matchOf(*response->m_dataset));
    if (response) finalStatus = response->m_status;
    if (progress_) {
      progress_->setMessage("C-FIND: " + std::to_string(matches.size()) + " matches");
      if (progress_->isCanceled() && response && DICOM_PENDING_STATUS(response->m_status)) {
        sendCANCELRequest(presID);
        canceled = true;
        waitForNextResponse = OFFalse;
        return EC_Normal;
      }
    }
    return DcmSCU::handleFINDResponse(presID, response, waitForNextResponse);
  }

 private:
  FindMatch matchOf(DcmDataset& ds) const {
    // Values in UTF-8 whatever the node's Specific Character Set; a value that cannot be
    // converted stays as sent.
    ds.convertToUTF8();
    FindMatch m;
    auto take = [&](const Key& k) {
      OFString value;
      if (ds.tagExists(k.tag) && ds.findAndGetOFStringArray(k.tag, value).good())
        m[k.keyword] = trim(value);
      else if (ds.tagExists(k.tag))
        m[k.keyword] = "";
    };
    for (const Key& k : kStudyKeys) take(k);
    if (level_ == QueryLevel::Series)
      for (const Key& k : kSeriesKeys) take(k);
    return m;
  }

  const Progress::Range* progress_;
  QueryLevel level_;
};

}  // namespace

std::vector<FindMatch> find(const PacsNode& node, const LocalAe& local, const FindQuery& query,
                            const NetOptions& options, const Progress::Range* progress) {
  const bool series = query.level == QueryLevel::Series;
  if (series && query.studyInstanceUid.empty())
    throw DimseError("a series-level query needs the Study Instance UID of the study");
  const std::string dates = dateRange(query);

  DcmDataset keys;
  keys.putAndInsertString(DCM_QueryRetrieveLevel, series ? "SERIES" : "STUDY");
  const bool utf8 = isAscii(query.patientName) && isAscii(query.patientId) &&
                    isAscii(query.studyInstanceUid) && isAscii(query.accessionNumber);
  if (!utf8) keys.putAndInsertString(DCM_SpecificCharacterSet, "ISO_IR 192");
  const std::map<const char*, std::string> values = {
      {"PatientName", query.patientName},
      {"PatientID", query.patientId},
      {"StudyDate", dates},
      {"AccessionNumber", query.accessionNumber},
      {"StudyInstanceUID", query.studyInstanceUid},
      {"ModalitiesInStudy", series ? std::string() : query.modality},
      {"Modality", series ? query.modality : std::string()}};
  auto put = [&](const Key& k) {
    std::string value;
    for (const auto& [keyword, v] : values)
      if (std::string(keyword) == k.keyword) value = v;
    keys.putAndInsertString(k.tag, value.c_str());
  };
  // At series level the study's own counts and modalities are not asked for.
  for (const Key& k : kStudyKeys)
    if (!series || (k.tag != DCM_ModalitiesInStudy && k.tag != DCM_NumberOfStudyRelatedSeries &&
                    k.tag != DCM_NumberOfStudyRelatedInstances))
      put(k);
  if (series)
    for (const Key& k : kSeriesKeys) put(k);

  FindScu scu(node, local, options, progress, query.level);
  OFList<OFString> syntaxes;
  syntaxes.push_back(UID_LittleEndianExplicitTransferSyntax);
  syntaxes.push_back(UID_LittleEndianImplicitTransferSyntax);
  scu.addPresentationContext(UID_FINDStudyRootQueryRetrieveInformationModel, syntaxes);
  if (progress) progress->setBusy("C-FIND at " + nodeName(node));
  scu.connect();
  const T_ASC_PresentationContextID id =
      scu.contextFor(UID_FINDStudyRootQueryRetrieveInformationModel, "Study Root C-FIND");
  const OFCondition cond = scu.sendFINDRequest(id, &keys, nullptr);
  if (scu.canceled) {
    scu.abort();
    throw Canceled();
  }
  if (cond.bad()) {
    scu.abort();
    scu.check(cond, "C-FIND");
  }
  scu.release();
  if (scu.finalStatus != STATUS_Success && !DICOM_PENDING_STATUS(scu.finalStatus))
    throw DimseError("C-FIND refused by " + nodeName(node) + ": " +
                     DU_cfindStatusString(scu.finalStatus) + " (status " +
                     hexStatus(scu.finalStatus) + ")");
  if (progress) progress->setFraction(1);
  return scu.matches;
}

}  // namespace viren::dicomnet
