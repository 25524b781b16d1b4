#pragma once
/// \file Devices.h
/// The 6-DOF controllers VirEn knows (3Dconnexion's SpaceMouse family), their HID report
/// formats, and the decoder of their input reports into the device's state.
///
/// Two report formats (the report ID is the first byte of every report):
/// - Split (the older devices, e.g. SpaceNavigator 046d:c626): report 1 carries the translation
///   x, y, z and report 2 the rotation x, y, z, each as three little-endian int16 (7 bytes with
///   the ID); report 3 is the button bitmask (bit i of byte 1 + i / 8 is button i).
/// - Combined (the newer ones, e.g. SpaceMouse Compact 256f:c635): report 1 carries all six axes
///   (translation x, y, z, rotation x, y, z: 12 bytes after the ID, 13 with it); report 3 the
///   buttons as above.
/// Other report IDs (a wireless receiver's battery report, vendor reports) leave the state as it
/// is.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace viren::input {

enum class ReportFormat { Split, Combined };
/// "split" / "combined".
std::string formatName(ReportFormat f);

struct KnownDevice {
  std::uint16_t vendor = 0;
  std::uint16_t product = 0;
  std::string name;
  ReportFormat format = ReportFormat::Split;
  int buttons = 0;  ///< how many buttons the device has (the settings list that many)
};

/// The table of known devices. To support another device, add its row (DeviceTable.cpp).
const std::vector<KnownDevice>& knownDevices();
/// The row of vendor:product, null when it is not a known 6-DOF device.
const KnownDevice* findKnownDevice(std::uint16_t vendor, std::uint16_t product);
/// "046d:c626" (four lower-case hex digits each).
std::string vidPidText(std::uint16_t vendor, std::uint16_t product);
/// Reads "VID:PID" (hex, 1 to 4 digits each, optional 0x); throws viren::Error otherwise.
void parseVidPid(const std::string& text, std::uint16_t& vendor, std::uint16_t& product);

/// What the device reports now: the raw signed axis values and the buttons held.
struct DeviceState {
  std::array<int, 3> translation{0, 0, 0};
  std::array<int, 3> rotation{0, 0, 0};
  std::uint64_t buttons = 0;  ///< bit i: button i pressed
  bool operator==(const DeviceState& o) const = default;
};
/// The pressed buttons' numbers, ascending, counted from 0.
std::vector<int> pressedButtons(const DeviceState& state);

/// Applies one input report (`data[0]` is the report ID) of a device of `format` to `state`.
/// Returns false for a report ID the format does not use (the state is kept). Throws
/// viren::Error for an empty report or a known report shorter than its format requires (the
/// message names the report ID, its length and the length needed), leaving the state as it was.
bool applyReport(ReportFormat format, const std::uint8_t* data, std::size_t size,
                 DeviceState& state);

/// The bytes of one recorded report line: hex bytes separated by blanks ("01 64 00 ce ff"),
/// each one or two hex digits. Throws viren::Error for anything else (an empty line included).
std::vector<std::uint8_t> parseHexReport(const std::string& line);

}  // namespace viren::input
