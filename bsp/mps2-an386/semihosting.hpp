#pragma once
// The image's console and exit, through Arm semihosting (the debugger or QEMU executes the
// request when the core hits `bkpt 0xAB`). Only the two calls the image needs, so that no
// stdio (and with it no malloc) is linked in. Under QEMU: -semihosting-config enable=on.
namespace rths::target {

// SYS_WRITE0: writes a NUL-terminated string to the host's console.
void console_write(const char* text);

// SYS_GET_CMDLINE: the command line the host gives the image (QEMU:
// -semihosting-config ...,arg=A,arg=B gives "A B"), NUL-terminated in `buffer`. False when
// the host has none or it does not fit.
bool command_line(char* buffer, unsigned size);

// SYS_EXIT: ends the run. QEMU's exit status is 0 for `success`, 1 otherwise.
[[noreturn]] void semihosting_exit(bool success);

}  // namespace rths::target
