#!/bin/sh
# PID 1 of the User-Mode Linux guest (see build-machine-facts.md): load the CAN modules, make
# vcan0 and vcan1, run every scenario, power off. The kernel command line hands over
# RTHS_SESSION_DIR (results), RTHS_BIN, RTHS_TOOLS and RTHS_SOURCE as environment.
PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
export PATH RTHS_SESSION_DIR RTHS_BIN RTHS_TOOLS RTHS_SOURCE
mount -t proc proc /proc
mount -t sysfs sys /sys
mount -t tmpfs tmpfs /run 2>/dev/null
M=/usr/lib/uml/modules/$(uname -r)/kernel
for m in net/can/can.ko net/can/can-raw.ko net/can/can-bcm.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do
  insmod $M/$m
done
ip link set lo up
# Larger socket receive buffers: candump must not lose frames of the logged session.
echo 8388608 > /proc/sys/net/core/rmem_max
echo 1048576 > /proc/sys/net/core/rmem_default
# vcan0 and vcan1 classic buses (MTU 16: a CAN FD frame is refused), vcan2 a CAN FD one (MTU 72)
# for the XCP-on-CAN-FD scenario.
for i in vcan0 vcan1; do ip link add dev $i type vcan && ip link set $i mtu 16 && ip link set $i up; done
ip link add dev vcan2 type vcan && ip link set vcan2 mtu 72 && ip link set vcan2 up
/bin/bash "$RTHS_SOURCE/tests/can/uml/scenarios.sh" > "$RTHS_SESSION_DIR/session.log" 2>&1
echo "SESSION DONE" >> "$RTHS_SESSION_DIR/session.log"
sync
poweroff -f
