#!/bin/sh
# Prints the udev rule of the 6-DOF devices VirEn knows (modules/input/logic/DeviceTable.cpp)
# on stdout. After adding a device to the table, regenerate the rule from the repository root:
#   packaging/udev/generate-6dof-rules.sh > packaging/udev/70-viren-6dof.rules
# (the unit test InputDevices.UdevRuleListsEveryKnownDevice fails until the rule lists it).
set -eu
table="$(dirname "$0")/../../modules/input/logic/DeviceTable.cpp"
cat <<'HEAD'
# VirEn: the logged-in user may read and write the hidraw nodes of 3Dconnexion's 6-DOF
# controllers (the SpaceMouse family), so that VirEn can use them without root.
# TAG+="uaccess" gives the user of the active seat access (systemd-logind, hence the name
# sorting before 73-seat-late.rules); MODE="0660" keeps everyone else out.
# Generated from modules/input/logic/DeviceTable.cpp by packaging/udev/generate-6dof-rules.sh:
# to support another device, add its row to the table and run that script (its comment says how).
# Installed by packaging/install-deps.sh into /etc/udev/rules.d, and by `cmake --install` into
# share/viren/udev. Plug the device in again after installing it.
HEAD
grep -o '{0x[0-9a-f]*, 0x[0-9a-f]*, "[^"]*"' "$table" |
  sed -E 's/\{0x([0-9a-f]+), 0x([0-9a-f]+), "([^"]*)"/# \3\nKERNEL=="hidraw*", SUBSYSTEM=="hidraw", ATTRS{idVendor}=="\1", ATTRS{idProduct}=="\2", MODE="0660", TAG+="uaccess"/'
