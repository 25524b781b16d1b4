// The report as HTML (self-contained: images as data URIs) and as PDF (the same body laid out by
// QTextDocument on A4 pages through QPdfWriter).

#include <QAbstractTextDocumentLayout>
#include <QBuffer>
#include <QPdfWriter>
#include <QTextDocument>
#include <QUrl>
#include <sstream>

#include "ReportPrivate.h"
#include "viren/core/Error.h"
#include "viren/report/Report.h"

namespace viren::report {
namespace detail {

std::string escapeHtml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char ch : text) {
    switch (ch) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      case '\n':
        out += "<br>";
        break;
      case '\r':
        break;
      default:
        out += ch;
    }
  }
  return out;
}

namespace {

void pairTable(std::ostringstream& h,
               const std::vector<std::pair<std::string, std::string>>& rows) {
  h << "<table cellspacing=\"0\" cellpadding=\"3\">\n";
  for (const auto& [k, v] : rows)
    h << "<tr><th align=\"left\">" << escapeHtml(k) << "</th><td>" << escapeHtml(v)
      << "</td></tr>\n";
  h << "</table>\n";
}

std::string viewTitle(const std::string& view) {
  if (view == "endoscopic") return "Endoscopic view";
  if (view == "axial") return "Axial";
  if (view == "coronal") return "Coronal";
  if (view == "sagittal") return "Sagittal";
  if (view == "overview") return "Overview";
  return view;
}

}  // namespace

std::string htmlBody(const ReportContent& c,
                     const std::function<std::string(const std::string& png)>& imageSource) {
  std::ostringstream h;
  h << "<h1>Virtual endoscopy report</h1>\n<p>Created " << escapeHtml(c.created)
    << " by VirEn Workstation.</p>\n";
  h << "<h2 id=\"patient\">Patient and study</h2>\n";
  pairTable(h, c.header);
  h << "<h2 id=\"procedure\">Procedure</h2>\n";
  pairTable(h, c.procedure);

  h << "<h2 id=\"findings\">Findings</h2>\n";
  if (c.findings.empty()) {
    h << "<p>No findings were marked.</p>\n";
  } else {
    h << "<table class=\"grid\" border=\"1\" cellspacing=\"0\" cellpadding=\"4\">\n"
         "<tr><th>No.</th><th>Category</th><th>Location along the path (mm)</th>"
         "<th>Size (mm)</th><th>Confidence</th><th>Note</th></tr>\n";
    for (const auto& f : c.findings)
      h << "<tr><td>" << f.number << "</td><td>" << escapeHtml(f.category) << "</td><td>"
        << (f.locationMm >= 0 ? oneDecimal(f.locationMm) : "-") << "</td><td>"
        << (f.sizeMm > 0 ? oneDecimal(f.sizeMm) : "-") << "</td><td>" << escapeHtml(f.confidence)
        << "</td><td>" << escapeHtml(f.note) << "</td></tr>\n";
    h << "</table>\n";
    for (const auto& f : c.findings) {
      h << "<h3 id=\"finding-" << f.number << "\">Finding " << f.number << ": "
        << escapeHtml(f.category) << "</h3>\n";
      if (f.keyImages.empty()) {
        h << "<p>No key images.</p>\n";
        continue;
      }
      h << "<table cellspacing=\"4\"><tr>\n";
      for (const auto& k : f.keyImages)
        h << "<td align=\"center\"><img src=\"" << imageSource(k.png) << "\" width=\"200\" alt=\""
          << escapeHtml(viewTitle(k.view)) << "\"><br>" << escapeHtml(viewTitle(k.view))
          << "</td>\n";
      h << "</tr></table>\n";
    }
  }

  h << "<h2 id=\"measurements\">Measurements</h2>\n";
  if (c.measurements.empty()) {
    h << "<p>No measurements.</p>\n";
  } else {
    h << "<table class=\"grid\" border=\"1\" cellspacing=\"0\" cellpadding=\"4\">\n"
         "<tr><th>Name</th><th>Kind</th><th>Value</th><th>Unit</th></tr>\n";
    for (const auto& m : c.measurements)
      h << "<tr><td>" << escapeHtml(m.name) << "</td><td>" << escapeHtml(m.kind) << "</td><td>"
        << escapeHtml(m.value.empty() ? "-" : m.value) << "</td><td>" << escapeHtml(m.unit)
        << "</td></tr>\n";
    h << "</table>\n";
  }

  h << "<h2 id=\"profile\">Lumen profile</h2>\n";
  if (c.profilePng.empty()) {
    // Why not, as the procedure says it (a profile that failed), else the usual reason.
    std::string why = "the study has no path with a lumen";
    for (const auto& [label, value] : c.procedure)
      if (label == "Lumen profile") why = value;
    h << "<p>No lumen profile (" << escapeHtml(why) << ").</p>\n";
  } else {
    h << "<p><img src=\"" << imageSource(c.profilePng)
      << "\" width=\"640\" alt=\"Lumen profile\"></p>\n";
    if (c.stenoses.empty()) {
      h << "<p>No stenosis of 20 % or more (diameter).</p>\n";
    } else {
      h << "<table class=\"grid\" border=\"1\" cellspacing=\"0\" cellpadding=\"4\">\n"
           "<tr><th>Stenosis</th><th>Location (mm)</th><th>Extent (mm)</th>"
           "<th>Minimum diameter (mm)</th><th>Reference diameter (mm)</th>"
           "<th>Diameter stenosis (%)</th><th>Area stenosis (%)</th></tr>\n";
      int n = 0;
      for (const auto& s : c.stenoses)
        h << "<tr><td>" << ++n << "</td><td>" << oneDecimal(s.sMm) << "</td><td>"
          << oneDecimal(s.startMm) << " - " << oneDecimal(s.endMm) << "</td><td>"
          << oneDecimal(s.minDiameterMm) << "</td><td>" << oneDecimal(s.referenceDiameterMm)
          << "</td><td>" << oneDecimal(s.diameterStenosisPercent) << "</td><td>"
          << oneDecimal(s.areaStenosisPercent) << "</td></tr>\n";
      h << "</table>\n";
    }
  }

  h << "<h2 id=\"overview\">Overview</h2>\n";
  if (c.overviewPng.empty())
    h << "<p>No overview image.</p>\n";
  else
    h << "<p><img src=\"" << imageSource(c.overviewPng)
      << "\" width=\"420\" alt=\"Overview with the findings\"></p>\n";

  h << "<h2 id=\"impression\">Impression</h2>\n<p>"
    << (c.impression.empty() ? std::string("-") : escapeHtml(c.impression)) << "</p>\n";
  return h.str();
}

}  // namespace detail

std::string reportHtml(const ReportContent& c) {
  std::ostringstream h;
  h << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
       "<title>Virtual endoscopy report</title>\n<style>\n"
       "body { font-family: sans-serif; margin: 2em; }\n"
       "table.grid { border-collapse: collapse; }\n"
       "th { text-align: left; }\n"
       "</style>\n</head>\n<body>\n";
  h << detail::htmlBody(c, [](const std::string& png) {
    return "data:image/png;base64," + QByteArray::fromStdString(png).toBase64().toStdString();
  });
  h << "</body>\n</html>\n";
  return h.str();
}

std::string reportPdf(const ReportContent& c, int* pages) {
  detail::requireGuiApplication("the PDF report");
  QByteArray bytes;
  QBuffer buffer(&bytes);
  buffer.open(QIODevice::WriteOnly);
  int pageCount = 0;
  {
    QPdfWriter writer(&buffer);
    writer.setPageSize(QPageSize(QPageSize::A4));
    writer.setPageMargins(QMarginsF(15, 15, 15, 15), QPageLayout::Millimeter);
    writer.setResolution(150);
    writer.setTitle("Virtual endoscopy report");
    writer.setCreator("VirEn Workstation");
    QTextDocument doc;
    // Laid out on the writer's pages (its resolution, A4 less the margins), so the document's
    // page count is the PDF's.
    doc.documentLayout()->setPaintDevice(&writer);
    doc.setPageSize(writer.pageLayout().paintRectPixels(writer.resolution()).size());
    doc.setDefaultStyleSheet("th { text-align: left; }");
    int n = 0;
    doc.setHtml(QString::fromStdString(detail::htmlBody(c, [&](const std::string& png) {
      const QString name = QString("viren-report-image:%1").arg(n++);
      doc.addResource(QTextDocument::ImageResource, QUrl(name), detail::decodePng(png));
      return name.toStdString();
    })));
    pageCount = doc.pageCount();
    doc.print(&writer);
  }
  buffer.close();
  if (bytes.isEmpty()) throw Error("the PDF report could not be laid out");
  if (pages) *pages = pageCount;
  return bytes.toStdString();
}

}  // namespace viren::report
