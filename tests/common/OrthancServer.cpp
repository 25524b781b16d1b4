#include "OrthancServer.h"

#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcmetinf.h>
#include <gdcmImageWriter.h>
#include <gdcmWriter.h>

#include <QDir>
#include <QElapsedTimer>
#include <QFile>
#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <QProcess>
#include <QTcpServer>
#include <QTcpSocket>
#include <QTemporaryDir>
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "DicomSeriesWriter.h"
#include "TestData.h"

namespace viren::test {

namespace {

constexpr const char* kOrthanc = "/usr/sbin/Orthanc";

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

}  // namespace

int freeTcpPort() {
  QTcpServer server;
  if (!server.listen(QHostAddress::LocalHost, 0)) return 0;
  const int port = server.serverPort();
  server.close();
  return port;
}

OrthancServer::OrthancServer() = default;

OrthancServer::OrthancServer(Options options) : options_(std::move(options)) {}

OrthancServer::~OrthancServer() { stop(); }

void OrthancServer::stop() {
  if (!process_) return;
  if (process_->state() != QProcess::NotRunning) {
    // Orthanc takes seconds to stop in order; its storage is thrown away, so after a short
    // grace it is killed.
    process_->terminate();
    if (!process_->waitForFinished(300)) {
      process_->kill();
      process_->waitForFinished(5000);
    }
  }
  process_.reset();
}

std::string OrthancServer::log() const {
  if (!dir_) return {};
  return readFile(dir_->filePath("orthanc.log").toStdString());
}

bool OrthancServer::start(std::string* why) {
  auto fail = [&](const std::string& reason) {
    if (why) *why = reason;
    stop();
    return false;
  };
  if (!QFile::exists(kOrthanc)) return fail(kOrthancMissing);
  dir_ = std::make_unique<QTemporaryDir>(QDir::tempPath() + "/viren_orthanc_XXXXXX");
  if (!dir_->isValid()) return fail("cannot create a temporary folder for Orthanc");
  dicomPort_ = freeTcpPort();
  httpPort_ = freeTcpPort();
  while (httpPort_ == dicomPort_) httpPort_ = freeTcpPort();
  if (!dicomPort_ || !httpPort_) return fail("no free TCP port on 127.0.0.1");

  QJsonObject modalities;
  for (const auto& [name, m] : options_.modalities)
    modalities[QString::fromStdString(name)] =
        QJsonArray{QString::fromStdString(std::get<0>(m)), QString::fromStdString(std::get<1>(m)),
                   std::get<2>(m)};
  const QString storage = dir_->filePath("storage");
  QJsonObject config{
      {"Name", "VirEnTestOrthanc"},
      {"StorageDirectory", storage},
      {"IndexDirectory", storage},
      {"Plugins", QJsonArray{}},
      {"HttpServerEnabled", true},
      {"HttpPort", httpPort_},
      {"RemoteAccessAllowed", false},
      {"AuthenticationEnabled", false},
      {"OrthancExplorerEnabled", false},
      {"WebDavEnabled", false},
      {"DicomServerEnabled", true},
      {"DicomAet", QString::fromStdString(options_.aet)},
      {"DicomPort", dicomPort_},
      {"DicomCheckCalledAet", true},
      {"DicomCheckModalityHost", false},
      {"DicomAlwaysAllowEcho", true},
      {"DicomAlwaysAllowStore", true},
      // Find, get and move only for the modalities listed (an unknown calling AE is refused).
      {"DicomAlwaysAllowFind", false},
      {"DicomAlwaysAllowGet", false},
      {"DicomAlwaysAllowMove", false},
      {"DicomModalities", modalities},
      {"DicomScpTimeout", options_.scpTimeoutSeconds},
      {"DicomScuTimeout", 10},
      {"DefaultEncoding", "Latin1"},
      {"UnknownSopClassAccepted", false},
      {"SaveJobs", false},
      {"ConcurrentJobs", 2},
  };
  const QString configFile = dir_->filePath("orthanc.json");
  {
    QFile f(configFile);
    if (!f.open(QIODevice::WriteOnly) || f.write(QJsonDocument(config).toJson()) < 0 || !f.flush())
      return fail("cannot write " + configFile.toStdString());
  }
  process_ = std::make_unique<QProcess>();
  process_->setProgram(kOrthanc);
  process_->setArguments({configFile});
  process_->setWorkingDirectory(dir_->path());
  process_->setStandardOutputFile(dir_->filePath("orthanc.log"));
  process_->setStandardErrorFile(dir_->filePath("orthanc.log"), QIODevice::Append);
  process_->start();
  if (!process_->waitForStarted(5000))
    return fail("cannot start " + std::string(kOrthanc) + ": " +
                process_->errorString().toStdString());
  QElapsedTimer timer;
  timer.start();
  while (timer.elapsed() < 20000) {
    std::string body;
    if (http("GET", "/system", "", &body) == 200) return true;
    if (process_->state() == QProcess::NotRunning || process_->waitForFinished(200)) {
      std::string log = this->log();
      if (log.size() > 2000) log = log.substr(log.size() - 2000);
      return fail("Orthanc exited at start (code " + std::to_string(process_->exitCode()) +
                  "): " + log);
    }
  }
  std::string log = this->log();
  if (log.size() > 2000) log = log.substr(log.size() - 2000);
  return fail("Orthanc did not answer on its HTTP port within 20 s: " + log);
}

int OrthancServer::http(const std::string& method, const std::string& path,
                        const std::string& requestBody, std::string* body) {
  QTcpSocket socket;
  socket.connectToHost(QHostAddress::LocalHost, static_cast<quint16>(httpPort_));
  if (!socket.waitForConnected(2000)) return -1;
  std::string request = method + " " + path +
                        " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(httpPort_) +
                        "\r\nConnection: close\r\n";
  if (method == "POST" || method == "PUT")
    request +=
        "Content-Type: application/dicom\r\nContent-Length: " + std::to_string(requestBody.size()) +
        "\r\n";
  request += "\r\n";
  request += requestBody;
  std::size_t written = 0;
  while (written < request.size()) {
    const qint64 n =
        socket.write(request.data() + written, static_cast<qint64>(request.size() - written));
    if (n < 0) return -1;
    written += static_cast<std::size_t>(n);
    if (!socket.waitForBytesWritten(30000) && socket.bytesToWrite() > 0) return -1;
  }
  while (socket.bytesToWrite() > 0)
    if (!socket.waitForBytesWritten(30000)) return -1;
  // Connection: close - the answer ends when Orthanc closes the connection.
  std::string answer;
  QElapsedTimer timer;
  timer.start();
  while (timer.elapsed() < 60000) {
    if (socket.bytesAvailable() == 0 && !socket.waitForReadyRead(1000)) {
      if (socket.state() != QAbstractSocket::ConnectedState) break;
      continue;
    }
    const QByteArray chunk = socket.readAll();
    answer.append(chunk.constData(), static_cast<std::size_t>(chunk.size()));
  }
  const QByteArray rest = socket.readAll();
  answer.append(rest.constData(), static_cast<std::size_t>(rest.size()));
  // "HTTP/1.1 200 OK\r\n...\r\n\r\nBODY"
  if (answer.compare(0, 5, "HTTP/") != 0) return -1;
  const auto sp = answer.find(' ');
  const auto headerEnd = answer.find("\r\n\r\n");
  if (sp == std::string::npos || headerEnd == std::string::npos) return -1;
  if (body) *body = answer.substr(headerEnd + 4);
  return std::atoi(answer.c_str() + sp + 1);
}

bool OrthancServer::upload(const std::string& dicomFile, std::string* why) {
  const std::string bytes = readFile(dicomFile);
  if (bytes.empty()) {
    if (why) *why = "cannot read " + dicomFile;
    return false;
  }
  std::string body;
  const int status = http("POST", "/instances", bytes, &body);
  if (status != 200) {
    if (why)
      *why = "Orthanc refused " + dicomFile + " (HTTP " + std::to_string(status) + "): " + body;
    return false;
  }
  return true;
}

bool OrthancServer::uploadAll(const std::vector<std::string>& files, std::string* why) {
  return std::all_of(files.begin(), files.end(),
                     [&](const std::string& f) { return upload(f, why); });
}

int OrthancServer::countInstances() {
  std::string body;
  if (http("GET", "/statistics", "", &body) != 200) return -1;
  const QJsonObject o = QJsonDocument::fromJson(QByteArray::fromStdString(body)).object();
  return o.contains("CountInstances") ? o.value("CountInstances").toInt() : -1;
}

namespace {

void setIdentity(gdcm::DataSet& ds, const SyntheticSeries& s) {
  DicomIdentity id;
  id.characterSet = s.characterSet;
  id.patientName = s.patientName;
  id.patientId = s.patientId;
  id.patientBirthDate = s.patientBirthDate;
  id.patientSex = s.patientSex;
  id.studyDate = s.studyDate;
  id.studyDescription = s.studyDescription;
  id.seriesNumber = s.seriesNumber;
  setDicomIdentity(ds, id);
  setDicomString(ds, 0x0020, 0x000D, gdcm::VR::UI, s.studyUid);
  setDicomString(ds, 0x0020, 0x000E, gdcm::VR::UI, s.seriesUid);
  setDicomString(ds, 0x0008, 0x0030, gdcm::VR::TM, s.studyTime);
  setDicomString(ds, 0x0008, 0x0050, gdcm::VR::SH, s.accessionNumber);
  setDicomString(ds, 0x0008, 0x0060, gdcm::VR::CS, s.modality);
  setDicomString(ds, 0x0008, 0x103E, gdcm::VR::LO, s.seriesDescription);
  setDicomString(ds, 0x0020, 0x0010, gdcm::VR::SH, "1");  // Study ID
}

}  // namespace

std::vector<std::string> writeSyntheticSeries(const std::string& dir, const SyntheticSeries& s) {
  std::filesystem::create_directories(dir);
  std::vector<std::string> files;
  std::vector<std::int16_t> pixels(static_cast<std::size_t>(s.cols) * s.rows);
  for (int k = 0; k < s.slices; ++k) {
    for (int j = 0; j < s.rows; ++j)
      for (int i = 0; i < s.cols; ++i)
        pixels[static_cast<std::size_t>(i + s.cols * j)] =
            static_cast<std::int16_t>((i + 3 * j + 100 * k) % 2000 - 1000);
    DicomSlice slice;
    slice.cols = static_cast<unsigned>(s.cols);
    slice.rows = static_cast<unsigned>(s.rows);
    slice.position = {-0.5 * s.cols, -0.5 * s.rows, 1.5 * k};
    slice.sliceSpacing = 1.5;
    slice.colSpacing = slice.rowSpacing = 0.7;
    slice.intercept = 0;
    slice.pixels = {reinterpret_cast<const char*>(pixels.data()), pixels.size() * 2};
    gdcm::ImageWriter writer;
    setDicomImage(writer.GetImage(), slice);
    gdcm::DataSet& ds = writer.GetFile().GetDataSet();
    setDicomString(ds, 0x0008, 0x0016, gdcm::VR::UI, kCtImageStorage);
    setDicomString(ds, 0x0008, 0x0018, gdcm::VR::UI, s.seriesUid + "." + std::to_string(k + 1));
    setDicomString(ds, 0x0020, 0x0013, gdcm::VR::IS, std::to_string(k + 1));
    setIdentity(ds, s);
    const std::string file = dir + "/" + std::to_string(k + 1) + ".dcm";
    writer.SetFileName(file.c_str());
    if (!writer.Write()) return {};
    files.push_back(file);
  }
  return files;
}

bool writeEncapsulatedPdf(const std::string& file, const SyntheticSeries& identity,
                          const std::string& sopInstanceUid, const std::string& pdfBytes) {
  gdcm::Writer writer;
  gdcm::File& f = writer.GetFile();
  gdcm::DataSet& ds = f.GetDataSet();
  SyntheticSeries s = identity;
  s.modality = "DOC";
  setIdentity(ds, s);
  setDicomString(ds, 0x0008, 0x0016, gdcm::VR::UI, "1.2.840.10008.5.1.4.1.1.104.1");
  setDicomString(ds, 0x0008, 0x0018, gdcm::VR::UI, sopInstanceUid);
  setDicomString(ds, 0x0008, 0x0064, gdcm::VR::CS, "WSD");  // Conversion Type
  setDicomString(ds, 0x0020, 0x0013, gdcm::VR::IS, "1");
  setDicomString(ds, 0x0042, 0x0010, gdcm::VR::ST, "Report");  // Document Title
  setDicomString(ds, 0x0028, 0x0301, gdcm::VR::CS, "NO");      // Burned In Annotation
  setDicomString(ds, 0x0042, 0x0012, gdcm::VR::LO, "application/pdf");
  std::string bytes = pdfBytes;
  if (bytes.size() % 2) bytes.push_back('\0');
  gdcm::DataElement doc(gdcm::Tag(0x0042, 0x0011));
  doc.SetVR(gdcm::VR::OB);
  doc.SetByteValue(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  ds.Replace(doc);
  f.GetHeader().SetDataSetTransferSyntax(gdcm::TransferSyntax::ExplicitVRLittleEndian);
  writer.SetFileName(file.c_str());
  return writer.Write();
}

std::vector<std::string> writeJpeg2000Copies(const std::string& dir, const std::string& studyUid,
                                             const std::string& seriesUid,
                                             const std::string& patientId, std::string* why) {
  const auto source = sharedData("dicom_jpeg2000_series");
  if (source.empty()) {
    if (why) *why = "shared data 'dicom_jpeg2000_series' not found (../shared/data)";
    return {};
  }
  std::vector<std::filesystem::path> inputs;
  for (const auto& e : std::filesystem::directory_iterator(source))
    if (e.is_regular_file()) inputs.push_back(e.path());
  std::sort(inputs.begin(), inputs.end());
  std::filesystem::create_directories(dir);
  std::vector<std::string> files;
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    DcmFileFormat ff;
    if (ff.loadFile(inputs[i].c_str()).bad()) {
      if (why) *why = "cannot read " + inputs[i].string();
      return {};
    }
    DcmMetaInfo* meta = ff.getMetaInfo();
    DcmDataset* ds = ff.getDataset();
    OFString sopClass, sopInstance;
    meta->findAndGetOFString(DCM_MediaStorageSOPClassUID, sopClass);
    meta->findAndGetOFString(DCM_MediaStorageSOPInstanceUID, sopInstance);
    ds->putAndInsertString(DCM_SOPClassUID, sopClass.c_str());
    ds->putAndInsertString(DCM_SOPInstanceUID, sopInstance.c_str());
    ds->putAndInsertString(DCM_StudyInstanceUID, studyUid.c_str());
    ds->putAndInsertString(DCM_SeriesInstanceUID, seriesUid.c_str());
    ds->putAndInsertString(DCM_PatientID, patientId.c_str());
    ds->putAndInsertString(DCM_PatientName, "JPEG2000^REAL");
    const std::string out = dir + "/" + std::to_string(i + 1) + ".dcm";
    if (ff.saveFile(out.c_str(), EXS_Unknown).bad()) {
      if (why) *why = "cannot write " + out;
      return {};
    }
    files.push_back(out);
  }
  return files;
}

}  // namespace viren::test
