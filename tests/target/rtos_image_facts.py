#!/usr/bin/env python3
"""Facts about a FreeRTOS image read from its ELF and map file (standard library only):

  rtos_image_facts.py kernel-footprint IMAGE.map
      flash and RAM taken by the kernel's own objects (tasks.c, queue.c, list.c, port.c),
      from the linker's map (what --gc-sections kept), as "kernel_flash_bytes=N" lines.
  rtos_image_facts.py isr-calls IMAGE.elf HANDLER [MUST_REACH]
      every function the interrupt handler can reach through direct calls and branches (from
      the disassembly), and whether any of them belongs to the kernel; exit 1 if one does, if
      a reachable function makes an indirect call (the walk would then be incomplete), or if
      no reachable name contains MUST_REACH (default NumericalSubstructure: the tick's work).
"""
import re
import subprocess
import sys

KERNEL_OBJECTS = ("tasks.c.obj", "queue.c.obj", "list.c.obj", "port.c.obj")
# The kernel's public names (FreeRTOS naming: type prefix + module) and its port's.
KERNEL_NAME = re.compile(r"^(x|v|ux|pv|ul|uc|e|prv)(Task|Queue|List|Port|Timer|EventGroup|StreamBuffer)|^vApplication|^pxPort|^pxCurrentTCB")


def kernel_footprint(map_path):
    flash = ram = 0
    pending_section = None
    in_discarded = False
    with open(map_path) as f:
        for line in f:
            if line.startswith("Discarded input sections"):
                in_discarded = True
            elif line.startswith("Memory Configuration"):
                in_discarded = False
            if in_discarded:
                continue
            m = re.match(r"^ (\.[\w.$]+)\s*$", line)
            if m:
                pending_section = m.group(1)
                continue
            m = re.match(r"^ (\.[\w.$]+)?\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S+)", line)
            if not m:
                pending_section = None
                continue
            section = m.group(1) or pending_section
            pending_section = None
            size = int(m.group(3), 16)
            if section is None or not m.group(4).endswith(KERNEL_OBJECTS):
                continue
            if section.startswith((".text", ".rodata")):
                flash += size
            elif section.startswith(".data"):
                flash += size
                ram += size
            elif section.startswith((".bss", "COMMON")):
                ram += size
    print(f"kernel_flash_bytes={flash}")
    print(f"kernel_ram_bytes={ram}")


def isr_calls(elf, handler, must_reach="NumericalSubstructure"):
    disassembly = subprocess.run(["arm-none-eabi-objdump", "-d", "--no-show-raw-insn", elf],
                                 check=True, capture_output=True, text=True).stdout
    functions = {}
    current = None
    for line in disassembly.splitlines():
        m = re.match(r"^[0-9a-f]+ <([^>]+)>:$", line)
        if m:
            current = m.group(1)
            functions[current] = []
            continue
        if current is None:
            continue
        m = re.search(r"\s(bl|blx|b|b\.w|b[a-z]{2}(?:\.w|\.n)?)\s+[0-9a-f]+ <([^>+]+)(\+0x[0-9a-f]+)?>", line)
        if m and m.group(2) != current:
            functions[current].append(m.group(2))
        elif re.search(r"\s(blx|bx)\s+r([0-9]|1[0-2])\b", line):
            functions[current].append("*indirect*")
    if handler not in functions:
        print(f"isr-calls: no function {handler} in {elf}", file=sys.stderr)
        return 1
    seen, stack = set(), [handler]
    while stack:
        name = stack.pop()
        if name in seen:
            continue
        seen.add(name)
        stack.extend(functions.get(name, []))
    kernel = sorted(n for n in seen if KERNEL_NAME.search(n))
    indirect = "*indirect*" in seen
    print(f"{handler} reaches {len(seen) - indirect} functions; kernel functions among them: {kernel or 'none'}")
    if indirect:
        print("isr-calls: an indirect call is reachable: the walk is incomplete", file=sys.stderr)
    # The walk must have found the tick's work (the substructure step is out of line), or it
    # proves nothing.
    if not any(must_reach in n for n in seen):
        print(f"isr-calls: no function named like {must_reach} among them: not the handler meant?", file=sys.stderr)
        return 1
    return 1 if kernel or indirect else 0


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "kernel-footprint":
        kernel_footprint(sys.argv[2])
    elif len(sys.argv) in (4, 5) and sys.argv[1] == "isr-calls":
        sys.exit(isr_calls(*sys.argv[2:]))
    else:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
