#!/bin/sh
# PID 1 of the User-Mode Linux guest of the A53 CAN session (../../shared/spec/build-machine-facts.md):
# the CAN modules, vcan0 (the image's bus, bridged into QEMU) and vcan1 (the tool's side of the
# fault relay), both CAN FD capable (MTU 72) before QEMU starts (with a smaller MTU QEMU's FD
# frames vanish), then scenarios.sh, then power off.
PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
export PATH RTHS_SESSION_DIR RTHS_BIN RTHS_TOOLS RTHS_SOURCE RTHS_A53_IMAGE
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t tmpfs tmpfs /run 2>/dev/null
M=/usr/lib/uml/modules/$(uname -r)/kernel
for m in net/can/can.ko net/can/can-raw.ko net/can/can-bcm.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do
  insmod $M/$m
done
ip link set lo up
echo 8388608 > /proc/sys/net/core/rmem_max
echo 1048576 > /proc/sys/net/core/rmem_default
for i in vcan0 vcan1; do ip link add dev $i type vcan && ip link set $i mtu 72 && ip link set $i up; done
/bin/bash "$RTHS_SOURCE/tests/can-a53/scenarios.sh" > "$RTHS_SESSION_DIR/session.log" 2>&1
echo "SESSION DONE" >> "$RTHS_SESSION_DIR/session.log"
sync
poweroff -f
