/// \file HidDecodeCommand.cpp
/// `viren-cli hid-decode --device VID:PID [FILE]`: recorded HID input reports (hex lines) through
/// the device's report decoder, one JSON line of the device's state per report. The arguments,
/// the output and the exit codes are a contract (issue 17; tests/unit/input_cli).

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "InputModule.h"
#include "viren/core/CliArgs.h"
#include "viren/core/CliCommand.h"
#include "viren/core/Error.h"
#include "viren/input/Devices.h"

namespace viren {

namespace {

QJsonArray ints(const std::array<int, 3>& v) { return {v[0], v[1], v[2]}; }

class HidDecodeCommand : public CliCommand {
 public:
  std::string name() const override { return "hid-decode"; }
  std::string summary() const override {
    return "decode recorded HID reports of a 6-DOF device (hex lines) into axes and buttons";
  }
  std::string usage() const override {
    return "usage: viren-cli hid-decode --device VID:PID [FILE]\n"
           "Reads recorded HID input reports of the device VID:PID (hex, e.g. 046d:c626; one\n"
           "of the 6-DOF devices `viren-cli input-devices` knows) from FILE, or from stdin\n"
           "without FILE: one report per line as hex bytes with the report ID first\n"
           "(\"01 64 00 ce ff 00 00\"; bytes of one or two hex digits separated by blanks;\n"
           "blank lines are skipped). Prints one JSON line per report with the device's state\n"
           "after it: {\"buttons\":[...],\"rotation\":[x,y,z],\"translation\":[x,y,z]} -\n"
           "translation and rotation as the raw signed axis values, buttons as the pressed\n"
           "buttons' numbers counted from 0. A report ID the device's format does not use (a\n"
           "battery report) leaves the state as it was and still prints a line.\n"
           "  --device  the device whose report format decodes the lines (split: report 1\n"
           "            translation, 2 rotation; combined: report 1 all six axes; 3 buttons)\n"
           "Exit 2 with the reason on stderr for a device not in the table (or not VID:PID),\n"
           "a FILE that cannot be read, or a malformed line (not hex bytes, or a report\n"
           "shorter than its format needs): the message names the line; the lines before it\n"
           "were printed already.\n";
  }

  int run(const std::vector<std::string>& args, CliContext& ctx) const override {
    const CliArgs a(args, {"device"});
    a.requirePositional(0, 1, "at most one FILE of recorded reports (none: stdin)");
    const std::string deviceText = a.required("device");
    std::uint16_t vendor = 0, product = 0;
    input::parseVidPid(deviceText, vendor, product);
    const input::KnownDevice* device = input::findKnownDevice(vendor, product);
    if (!device) {
      std::string known;
      for (const input::KnownDevice& d : input::knownDevices())
        known += (known.empty() ? "" : ", ") + input::vidPidText(d.vendor, d.product);
      throw Error("--device " + deviceText + " is not a 6-DOF device VirEn knows (" + known + ")");
    }
    std::ifstream file;
    std::istream* in = &std::cin;
    std::string source = "stdin";
    if (!a.positional().empty()) {
      source = a.positional()[0];
      std::error_code ec;
      if (std::filesystem::is_directory(source, ec))
        throw IoError("cannot read " + source + ": it is a folder, not a file of reports");
      file.open(source, std::ios::binary);
      if (!file) throw IoError("cannot read " + source + ": " + std::strerror(errno));
      in = &file;
    }
    input::DeviceState state;
    std::string line;
    // A HID report is at most 64 bytes (192 characters as hex); a longer line (a binary file,
    // /dev/zero) is refused before it fills the memory.
    constexpr std::size_t kMaxLine = 4096;
    const auto readLine = [&](std::string& out) {
      out.clear();
      for (int c; (c = in->get()) != std::char_traits<char>::eof();) {
        if (c == '\n') return true;
        if (out.size() >= kMaxLine) return true;  // refused below, by its length
        out.push_back(static_cast<char>(c));
      }
      return !out.empty();
    };
    for (long number = 1; readLine(line); ++number) {
      if (ctx.progress.isCanceled()) throw Canceled();
      if (line.size() >= kMaxLine) {
        ctx.out.flush();
        throw Error(source + " line " + std::to_string(number) + ": longer than " +
                    std::to_string(kMaxLine) + " characters: not a report of hex bytes");
      }
      if (line.find_first_not_of(" \t\r\f\v") == std::string::npos) continue;
      try {
        const std::vector<std::uint8_t> report = input::parseHexReport(line);
        input::applyReport(device->format, report.data(), report.size(), state);
      } catch (const Error& e) {
        ctx.out.flush();
        throw Error(source + " line " + std::to_string(number) + ": " + e.what());
      }
      QJsonArray buttons;
      for (int b : input::pressedButtons(state)) buttons.append(b);
      const QJsonObject o{{"translation", ints(state.translation)},
                          {"rotation", ints(state.rotation)},
                          {"buttons", buttons}};
      ctx.out << QJsonDocument(o).toJson(QJsonDocument::Compact).toStdString() << std::endl;
    }
    if (in->bad()) throw IoError("reading " + source + " failed");
    return kExitOk;
  }
};

}  // namespace

std::unique_ptr<CliCommand> makeHidDecodeCommand() { return std::make_unique<HidDecodeCommand>(); }

}  // namespace viren
