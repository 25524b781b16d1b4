// The report logic without a display: its content from a study, the HTML (every section, the
// findings in path order with one-decimal mm, embedded images of the right sizes, escaping,
// anonymizing), the PDF (A4, its page count) and the DICOM instances (read back with GDCM), and
// failed writes that leave the old file.
#include <gtest/gtest.h>

#include <QByteArray>
#include <QImage>
#include <QRegularExpression>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>

#include <gdcmAttribute.h>
#include <gdcmReader.h>

#include "ReportFixture.h"
#include "SmallDisk.h"
#include "TestData.h"
#include "viren/core/Error.h"
#include "viren/report/Report.h"

using namespace viren;
using namespace viren::report;

namespace {

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

ReportContent contentOf(test::ReportStudy& s, bool anonymize = false) {
  test::ensureGuiApp();
  ReportOptions o;
  o.anonymize = anonymize;
  o.impression = "Two polyps.\nNo <mass>.";
  return buildContent(gatherInput(s.study), o);
}

// The text of a DICOM element, its padding removed ("" when absent).
std::string element(const gdcm::DataSet& ds, std::uint16_t g, std::uint16_t e) {
  const gdcm::Tag t(g, e);
  if (!ds.FindDataElement(t)) return {};
  const gdcm::ByteValue* bv = ds.GetDataElement(t).GetByteValue();
  if (!bv) return {};
  std::string s(bv->GetPointer(), bv->GetLength());
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  return s;
}

gdcm::DataSet readDicom(const std::string& bytes, gdcm::Reader& r) {
  std::istringstream in(bytes);
  r.SetStream(in);
  EXPECT_TRUE(r.Read());
  return r.GetFile().GetDataSet();
}

int pdfPages(const std::string& pdf) {
  // Page objects ("/Type /Page", not "/Type /Pages").
  int n = 0;
  for (std::size_t at = pdf.find("/Type /Page"); at != std::string::npos;
       at = pdf.find("/Type /Page", at + 1))
    n += pdf.compare(at, 12, "/Type /Pages") != 0;
  return n;
}

}  // namespace

TEST(Report, HtmlHoldsEverySectionAndTheFindingsInPathOrder) {
  test::ReportStudy s;
  const ReportContent c = contentOf(s);
  const std::string html = reportHtml(c);
  for (const char* id :
       {"patient", "procedure", "findings", "measurements", "profile", "overview", "impression"})
    EXPECT_NE(html.find(std::string("id=\"") + id + "\""), std::string::npos) << id;
  for (const char* text : {"DOE JANE", "PID-998877", "1961-02-03", "2026-12-20", "Thorax 1.0 B30f",
                           "General Hospital", "Colon", "80.0 mm", "Ruler 1", "5.0", "90.0"})
    EXPECT_NE(html.find(text), std::string::npos) << text;
  // The findings in path order (12.34, 40.06, 62.5 mm) with one decimal, numbered 1..3.
  ASSERT_EQ(c.findings.size(), 3u);
  EXPECT_EQ(c.findings[0].category, "mass");
  EXPECT_EQ(c.findings[1].category, "stenosis");
  EXPECT_EQ(c.findings[2].category, "polyp");
  const auto a = html.find("<td>1</td><td>mass</td><td>12.3</td><td>5.2</td>");
  const auto b = html.find("<td>2</td><td>stenosis</td><td>40.1</td><td>6.2</td>");
  const auto d = html.find("<td>3</td><td>polyp</td><td>62.5</td><td>4.2</td>");
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  ASSERT_NE(d, std::string::npos);
  EXPECT_LT(a, b);
  EXPECT_LT(b, d);
  // Text escaped, the impression's line break kept.
  EXPECT_NE(html.find("note 1 &lt;b&gt;&amp;"), std::string::npos);
  EXPECT_EQ(html.find("<b>&"), std::string::npos);
  EXPECT_NE(html.find("Two polyps.<br>No &lt;mass&gt;."), std::string::npos);
  // The stenosis of the tube (50 % in diameter at s = 50 mm) is found and listed.
  ASSERT_EQ(c.stenoses.size(), 1u);
  EXPECT_NEAR(c.stenoses[0].sMm, 50, 2);
  EXPECT_NE(html.find("<td>1</td><td>" + oneDecimal(c.stenoses[0].sMm) + "</td>"),
            std::string::npos);
}

TEST(Report, ImagesAreEmbeddedAsPngDataUrisOfTheirSizes) {
  test::ReportStudy s;
  const std::string html = reportHtml(contentOf(s));
  // No external reference: every src is a data URI.
  EXPECT_EQ(html.find("http:"), std::string::npos);
  EXPECT_EQ(html.find("https:"), std::string::npos);
  const QRegularExpression src("src=\"([^\"]*)\"");
  const QRegularExpression data("^data:image/png;base64,([A-Za-z0-9+/=]+)$");
  std::map<std::pair<int, int>, int> sizes;
  auto it = src.globalMatch(QString::fromStdString(html));
  int images = 0;
  while (it.hasNext()) {
    const QString uri = it.next().captured(1);
    const auto m = data.match(uri);
    ASSERT_TRUE(m.hasMatch()) << uri.left(60).toStdString();
    const QImage img = QImage::fromData(QByteArray::fromBase64(m.captured(1).toLatin1()), "PNG");
    ASSERT_FALSE(img.isNull());
    ++sizes[{img.width(), img.height()}];
    ++images;
  }
  // Three findings x (64 x 48 endoscopic + 40 x 30 axial), the 900 x 340 profile plot; no
  // overview (renderMissingImages was not called).
  EXPECT_EQ(images, 7);
  EXPECT_EQ((sizes[{64, 48}]), 3);
  EXPECT_EQ((sizes[{40, 30}]), 3);
  EXPECT_EQ((sizes[{900, 340}]), 1);
}

TEST(Report, AnonymizeRemovesNameIdAndBirthDateEverywhere) {
  test::ReportStudy s;
  const ReportContent c = contentOf(s, true);
  const std::string html = reportHtml(c);
  EXPECT_NE(html.find("anonymized"), std::string::npos);
  const std::string pdf = reportPdf(c);
  const DicomFiles dicom = reportDicom(c, pdf);
  // The page's text without its images (base64 holds any three letters by chance), then the
  // binary files, searched for texts long enough not to occur in them by chance.
  const std::string text =
      QString::fromStdString(html)
          .replace(QRegularExpression("data:image/png;base64,[A-Za-z0-9+/=]+"), "")
          .toStdString();
  for (const char* secret : {"DOE", "JANE", "PID-998877", "19610203", "1961-02-03"})
    EXPECT_EQ(text.find(secret), std::string::npos) << secret;
  std::vector<std::string> all{html, pdf, dicom.pdfInstance};
  for (const auto& k : dicom.keyImageInstances) all.push_back(k);
  for (const std::string& out : all)
    for (const char* secret : {"DOE^JANE", "DOE JANE", "PID-998877", "19610203", "1961-02-03"})
      EXPECT_EQ(out.find(secret), std::string::npos) << secret;
  gdcm::Reader r;
  const gdcm::DataSet ds = readDicom(dicom.pdfInstance, r);
  EXPECT_EQ(element(ds, 0x0010, 0x0010), "ANONYMIZED");
  EXPECT_EQ(element(ds, 0x0010, 0x0020), "");
  EXPECT_EQ(element(ds, 0x0010, 0x0030), "");
  EXPECT_EQ(element(ds, 0x0012, 0x0062), "YES");
  EXPECT_EQ(element(ds, 0x0010, 0x0040), "F");
  // Without anonymize they are there.
  const ReportContent plain = contentOf(s, false);
  gdcm::Reader r2;
  const gdcm::DataSet named = readDicom(reportDicom(plain, pdf).pdfInstance, r2);
  EXPECT_EQ(element(named, 0x0010, 0x0010), "DOE^JANE");
  EXPECT_EQ(element(named, 0x0010, 0x0020), "PID-998877");
  EXPECT_EQ(element(named, 0x0010, 0x0030), "19610203");
}

TEST(Report, PdfIsA4WithTheLaidOutPages) {
  test::ReportStudy few;
  int pagesFew = 0;
  const std::string pdfFew = reportPdf(contentOf(few), &pagesFew);
  EXPECT_EQ(pdfFew.rfind("%PDF-", 0), 0u);
  EXPECT_GE(pagesFew, 1);
  EXPECT_EQ(pdfPages(pdfFew), pagesFew);
  // Every page A4 in points (595 x 842).
  int a4 = 0;
  for (std::size_t at = pdfFew.find("/MediaBox [0 0 595.000000 842.000000]");
       at != std::string::npos; at = pdfFew.find("/MediaBox [0 0 595.000000 842.000000]", at + 1))
    ++a4;
  EXPECT_EQ(a4, pagesFew);
  // Images are in the PDF (image XObjects).
  EXPECT_NE(pdfFew.find("/Subtype /Image"), std::string::npos);
  std::vector<double> arcs;
  for (int i = 0; i < 10; ++i) arcs.push_back(5 + 7 * i);
  test::ReportStudy many(arcs);
  int pagesMany = 0;
  const std::string pdfMany = reportPdf(contentOf(many), &pagesMany);
  EXPECT_EQ(pdfPages(pdfMany), pagesMany);
  EXPECT_GT(pagesMany, pagesFew);
}

TEST(Report, DicomEncapsulatedPdfInTheSourceStudy) {
  test::ReportStudy s;
  const ReportContent c = contentOf(s);
  const std::string pdf = reportPdf(c);
  const DicomFiles dicom = reportDicom(c, pdf);
  gdcm::Reader r;
  const gdcm::DataSet ds = readDicom(dicom.pdfInstance, r);
  EXPECT_EQ(element(ds, 0x0008, 0x0016), kEncapsulatedPdfSopClass);
  EXPECT_EQ(element(ds, 0x0020, 0x000D), test::kStudyUid);
  EXPECT_EQ(element(ds, 0x0042, 0x0012), "application/pdf");
  EXPECT_EQ(element(ds, 0x0008, 0x0060), "DOC");
  const gdcm::ByteValue* doc = ds.GetDataElement(gdcm::Tag(0x0042, 0x0011)).GetByteValue();
  ASSERT_NE(doc, nullptr);
  ASSERT_GE(static_cast<std::size_t>(doc->GetLength()), pdf.size());
  EXPECT_EQ(std::string(doc->GetPointer(), pdf.size()), pdf);
  EXPECT_LE(static_cast<std::size_t>(doc->GetLength()),
            pdf.size() + 1);  // padded to an even length
  // The file meta information names the same SOP class.
  EXPECT_EQ(std::string(r.GetFile().GetHeader().GetMediaStorageAsString()).substr(0, 29),
            std::string(kEncapsulatedPdfSopClass));
  // Six key images as Secondary Capture in the same study, one new series, their sizes.
  ASSERT_EQ(dicom.keyImageInstances.size(), 6u);
  std::set<std::string> series, sops{element(ds, 0x0008, 0x0018)};
  for (std::size_t i = 0; i < dicom.keyImageInstances.size(); ++i) {
    gdcm::Reader ri;
    const gdcm::DataSet k = readDicom(dicom.keyImageInstances[i], ri);
    EXPECT_EQ(element(k, 0x0008, 0x0016), kSecondaryCaptureSopClass);
    EXPECT_EQ(element(k, 0x0020, 0x000D), test::kStudyUid);
    EXPECT_EQ(element(k, 0x0028, 0x0004), "RGB");
    series.insert(element(k, 0x0020, 0x000E));
    sops.insert(element(k, 0x0008, 0x0018));
    const gdcm::Attribute<0x0028, 0x0011> cols = [&] {
      gdcm::Attribute<0x0028, 0x0011> a;
      a.SetFromDataElement(k.GetDataElement(a.GetTag()));
      return a;
    }();
    EXPECT_EQ(cols.GetValue(), i % 2 == 0 ? 64 : 40);
    const gdcm::ByteValue* px = k.GetDataElement(gdcm::Tag(0x7FE0, 0x0010)).GetByteValue();
    ASSERT_NE(px, nullptr);
    EXPECT_EQ(static_cast<std::uint32_t>(px->GetLength()),
              i % 2 == 0 ? 64u * 48 * 3 : 40u * 30 * 3);
  }
  EXPECT_EQ(series.size(), 1u);
  EXPECT_EQ(sops.size(), 7u);  // every instance its own UID
  EXPECT_EQ(series.count(element(ds, 0x0020, 0x000E)), 0u);
}

TEST(Report, DicomFilesAreWrittenBesideTheReport) {
  test::ReportStudy s;
  const ReportContent c = contentOf(s);
  const auto dir = test::scratchDir("report_dicom");
  const std::string out = (dir / "report.dcm").string();
  const auto names = reportOutputs(c, out);
  ASSERT_EQ(names.size(), 7u);
  EXPECT_EQ(names[1], (dir / "report_key01.dcm").string());
  EXPECT_EQ(names[6], (dir / "report_key06.dcm").string());
  writeReport(c, out);
  for (const auto& n : names) EXPECT_TRUE(std::filesystem::exists(n)) << n;
  gdcm::Reader r;
  r.SetFileName(out.c_str());
  ASSERT_TRUE(r.Read());
  const std::string bytes = element(r.GetFile().GetDataSet(), 0x0042, 0x0011);
  EXPECT_EQ(bytes.rfind("%PDF-", 0), 0u);
  // HTML and PDF by their extensions; another extension is refused.
  writeReport(c, (dir / "report.HTML").string());
  EXPECT_EQ(slurp(dir / "report.HTML").rfind("<!DOCTYPE html>", 0), 0u);
  writeReport(c, (dir / "report.pdf").string());
  EXPECT_EQ(slurp(dir / "report.pdf").rfind("%PDF-", 0), 0u);
  EXPECT_THROW(writeReport(c, (dir / "report.txt").string()), Error);
  EXPECT_FALSE(std::filesystem::exists(dir / "report.txt"));
}

TEST(Report, AStudyWithoutPathOrFindings) {
  test::ensureGuiApp();
  Study study;
  auto ct = std::make_shared<Volume>(test::StenosisTube().ct->clone());
  study.addItem(std::make_shared<VolumeItem>(ct));
  const ReportContent c = buildContent(gatherInput(study), {});
  const std::string html = reportHtml(c);
  EXPECT_NE(html.find("No findings were marked."), std::string::npos);
  EXPECT_NE(html.find("No lumen profile"), std::string::npos);
  EXPECT_NE(html.find("No measurements."), std::string::npos);
  EXPECT_TRUE(c.profilePng.empty());
  // No Study Instance UID in the volume: the DICOM report gets a new one.
  gdcm::Reader r;
  const gdcm::DataSet ds = readDicom(reportDicom(c, reportPdf(c)).pdfInstance, r);
  EXPECT_GT(element(ds, 0x0020, 0x000D).size(), 10u);
  Study empty;
  EXPECT_THROW(gatherInput(empty), Error);
}

TEST(Report, AFailedWriteLeavesTheOldReport) {
  test::ReportStudy s;
  const ReportContent c = contentOf(s);
  {
    test::SmallDisk ro("report_ro", 1 << 20, true, "report.html", "old report");
    if (!ro.ok()) GTEST_SKIP() << ro.reason();
    EXPECT_THROW(writeReport(c, ro.path("report.html").string()), IoError);
    EXPECT_EQ(slurp(ro.path("report.html")), "old report");
  }
  for (const char* name : {"report.pdf", "report.dcm", "report.html"}) {
    // Room for the old file, not for the new one (the images alone are larger).
    test::SmallDisk full(std::string("report_full_") + name, 16 * 1024, false, name, "old");
    if (!full.ok()) GTEST_SKIP() << full.reason();
    EXPECT_THROW(writeReport(c, full.path(name).string()), IoError) << name;
    EXPECT_EQ(slurp(full.path(name)), "old") << name;
    EXPECT_EQ(full.fileCount(), 1u) << name;  // no temporary or key image file left
  }
}
