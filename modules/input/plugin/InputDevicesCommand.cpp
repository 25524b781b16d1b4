/// \file InputDevicesCommand.cpp
/// `viren-cli input-devices`: the 6-DOF devices attached that VirEn knows, whether each can be
/// opened and why not, as a JSON array. The output fields and the exit codes are a contract
/// (issue 17; tests/unit/input_cli/test_input_cli.cpp).

#include <QJsonArray>
#include <QJsonDocument>
#include <QJsonObject>
#include <ostream>

#include "InputModule.h"
#include "viren/core/CliArgs.h"
#include "viren/core/CliCommand.h"
#include "viren/input/DeviceManager.h"

namespace viren {

namespace {

class InputDevicesCommand : public CliCommand {
 public:
  std::string name() const override { return "input-devices"; }
  std::string summary() const override {
    return "the 6-DOF input devices attached (SpaceMouse family): can they be opened, why not";
  }
  std::string usage() const override {
    return "usage: viren-cli input-devices\n"
           "Lists the HID devices attached that VirEn can use as 6-DOF controllers (the\n"
           "3Dconnexion devices of its table; other HID devices are left out) and tries to\n"
           "open each (through hidapi's hidraw backend; closed again at once).\n"
           "Prints a JSON array, one object per device: \"vendor\" and \"product\" (four hex\n"
           "digits, \"046d\", \"c626\"), \"name\" (the table's), \"format\" (\"split\" or\n"
           "\"combined\" reports), \"buttons\" (how many), \"path\" (/dev/hidrawN),\n"
           "\"manufacturer\" and \"product_string\" (what the device says), \"can_open\" and\n"
           "\"why\" (\"\" when it can be opened; else the reason, e.g. no permission: install\n"
           "packaging/udev/70-viren-6dof.rules). [] when none is attached.\n"
           "VIREN_HID_REPLAY=FILE replays a recorded script instead of the real devices (the\n"
           "fake backend; its steps up to the first wait). Exit 0; exit 2 with the reason on\n"
           "stderr when the HID backend itself fails (hidapi cannot start, the replay file\n"
           "cannot be read or is malformed) or for arguments.\n";
  }

  int run(const std::vector<std::string>& args, CliContext& ctx) const override {
    const CliArgs a(args, {});
    a.requirePositional(0, 0, "no arguments");
    const std::unique_ptr<input::HidBackend> backend = input::makeDefaultBackend();
    QJsonArray out;
    for (const input::DeviceStatus& d : input::probeDevices(*backend)) {
      const std::string vidPid = input::vidPidText(d.info.vendor, d.info.product);
      out.append(QJsonObject{{"vendor", QString::fromStdString(vidPid.substr(0, 4))},
                             {"product", QString::fromStdString(vidPid.substr(5, 4))},
                             {"name", QString::fromStdString(d.known.name)},
                             {"format", QString::fromStdString(input::formatName(d.known.format))},
                             {"buttons", d.known.buttons},
                             {"path", QString::fromStdString(d.info.path)},
                             {"manufacturer", QString::fromStdString(d.info.manufacturer)},
                             {"product_string", QString::fromStdString(d.info.productName)},
                             {"can_open", d.open},
                             {"why", QString::fromStdString(d.whyNot)}});
    }
    ctx.out << QJsonDocument(out).toJson(QJsonDocument::Compact).toStdString() << "\n";
    return kExitOk;
  }
};

}  // namespace

std::unique_ptr<CliCommand> makeInputDevicesCommand() {
  return std::make_unique<InputDevicesCommand>();
}

}  // namespace viren
