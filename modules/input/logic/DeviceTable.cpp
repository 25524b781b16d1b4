#include <cctype>
#include <cstdio>
#include <optional>

#include "viren/core/Error.h"
#include "viren/input/Devices.h"

namespace viren::input {

std::string formatName(ReportFormat f) { return f == ReportFormat::Split ? "split" : "combined"; }

// The 6-DOF devices of 3Dconnexion (vendor 046d while they were Logitech's, 256f since). To
// support another device, add its row: vendor, product, name, report format, buttons.
const std::vector<KnownDevice>& knownDevices() {
  using F = ReportFormat;
  static const std::vector<KnownDevice> table = {
      {0x046d, 0xc603, "SpaceMouse Plus XT", F::Split, 11},
      {0x046d, 0xc605, "CadMan", F::Split, 4},
      {0x046d, 0xc606, "SpaceMouse Classic", F::Split, 8},
      {0x046d, 0xc621, "SpaceBall 5000", F::Split, 12},
      {0x046d, 0xc623, "SpaceTraveler", F::Split, 8},
      {0x046d, 0xc625, "SpacePilot", F::Split, 21},
      {0x046d, 0xc626, "SpaceNavigator", F::Split, 2},
      {0x046d, 0xc627, "SpaceExplorer", F::Split, 15},
      {0x046d, 0xc628, "SpaceNavigator for Notebooks", F::Split, 2},
      {0x046d, 0xc629, "SpacePilot Pro", F::Split, 31},
      {0x046d, 0xc62b, "SpaceMouse Pro", F::Combined, 15},
      {0x256f, 0xc62e, "SpaceMouse Wireless (cable)", F::Combined, 2},
      {0x256f, 0xc62f, "SpaceMouse Wireless (receiver)", F::Combined, 2},
      {0x256f, 0xc631, "SpaceMouse Pro Wireless (cable)", F::Combined, 15},
      {0x256f, 0xc632, "SpaceMouse Pro Wireless (receiver)", F::Combined, 15},
      {0x256f, 0xc633, "SpaceMouse Enterprise", F::Combined, 31},
      {0x256f, 0xc635, "SpaceMouse Compact", F::Combined, 2},
      {0x256f, 0xc652, "3Dconnexion Universal Receiver", F::Combined, 15},
  };
  return table;
}

const KnownDevice* findKnownDevice(std::uint16_t vendor, std::uint16_t product) {
  for (const KnownDevice& d : knownDevices())
    if (d.vendor == vendor && d.product == product) return &d;
  return nullptr;
}

std::string vidPidText(std::uint16_t vendor, std::uint16_t product) {
  char text[16];
  std::snprintf(text, sizeof text, "%04x:%04x", vendor, product);
  return text;
}

namespace {

/// The value of 1 to `maxDigits` hex digits; nullopt for anything else.
std::optional<unsigned> hexValue(const std::string& digits, std::size_t maxDigits) {
  if (digits.empty() || digits.size() > maxDigits) return std::nullopt;
  unsigned v = 0;
  for (char ch : digits) {
    const unsigned char u = static_cast<unsigned char>(ch);
    if (!std::isxdigit(u)) return std::nullopt;
    v = v * 16 + static_cast<unsigned>(std::isdigit(u) ? u - '0' : std::tolower(u) - 'a' + 10);
  }
  return v;
}

/// One to four hex digits, optional 0x.
std::uint16_t parseHex16(std::string s, const std::string& whole) {
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) s = s.substr(2);
  const std::optional<unsigned> v = hexValue(s, 4);
  if (!v) throw Error("'" + whole + "' is not VID:PID (hexadecimal, e.g. 046d:c626)");
  return static_cast<std::uint16_t>(*v);
}

std::int16_t le16(const std::uint8_t* p) {
  return static_cast<std::int16_t>(static_cast<std::uint16_t>(p[0] | (p[1] << 8)));
}

void needs(std::size_t size, std::size_t needed, int id, ReportFormat format) {
  if (size < needed)
    throw Error("report " + std::to_string(id) + " has " + std::to_string(size) + " bytes; the " +
                formatName(format) + " format's report " + std::to_string(id) + " has " +
                std::to_string(needed) + " (the report ID included)");
}

}  // namespace

void parseVidPid(const std::string& text, std::uint16_t& vendor, std::uint16_t& product) {
  const auto colon = text.find(':');
  if (colon == std::string::npos)
    throw Error("'" + text + "' is not VID:PID (hexadecimal, e.g. 046d:c626)");
  vendor = parseHex16(text.substr(0, colon), text);
  product = parseHex16(text.substr(colon + 1), text);
}

std::vector<int> pressedButtons(const DeviceState& state) {
  std::vector<int> out;
  for (int i = 0; i < 64; ++i)
    if (state.buttons & (std::uint64_t{1} << i)) out.push_back(i);
  return out;
}

bool applyReport(ReportFormat format, const std::uint8_t* data, std::size_t size,
                 DeviceState& state) {
  if (size == 0 || !data) throw Error("an empty report (no report ID)");
  const int id = data[0];
  if (id == 1 && format == ReportFormat::Split) {
    needs(size, 7, id, format);
    for (int a = 0; a < 3; ++a) state.translation[a] = le16(data + 1 + 2 * a);
    return true;
  }
  if (id == 1) {
    needs(size, 13, id, format);
    for (int a = 0; a < 3; ++a) state.translation[a] = le16(data + 1 + 2 * a);
    for (int a = 0; a < 3; ++a) state.rotation[a] = le16(data + 7 + 2 * a);
    return true;
  }
  if (id == 2 && format == ReportFormat::Split) {
    needs(size, 7, id, format);
    for (int a = 0; a < 3; ++a) state.rotation[a] = le16(data + 1 + 2 * a);
    return true;
  }
  if (id == 3) {
    needs(size, 2, id, format);
    std::uint64_t buttons = 0;
    for (std::size_t b = 1; b < size && b <= 8; ++b)
      buttons |= std::uint64_t{data[b]} << (8 * (b - 1));
    state.buttons = buttons;
    return true;
  }
  return false;
}

std::vector<std::uint8_t> parseHexReport(const std::string& line) {
  std::vector<std::uint8_t> out;
  std::size_t i = 0;
  while (i < line.size()) {
    const unsigned char c = static_cast<unsigned char>(line[i]);
    if (std::isspace(c)) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < line.size() && !std::isspace(static_cast<unsigned char>(line[j]))) ++j;
    const std::string token = line.substr(i, j - i);
    const std::optional<unsigned> v = hexValue(token, 2);
    if (!v) throw Error("'" + token + "' is not a byte (one or two hex digits, blank-separated)");
    out.push_back(static_cast<std::uint8_t>(*v));
    i = j;
  }
  if (out.empty()) throw Error("an empty report line");
  return out;
}

}  // namespace viren::input
