#!/usr/bin/env python3
"""Compiles one #include with a module's own flags and checks the build's answer.

    include_rule_check.py COMPILE_COMMANDS.json MODULE HEADER refused|allowed
    include_rule_check.py COMPILE_COMMANDS.json MODULE @PROBE.cpp refused|allowed [MESSAGE]

The flags are the ones the build itself uses for MODULE (the compile command of one of its
header checks, <build>/module-checks/MODULE/*.cpp, from compile_commands.json): the same
compiler, the same include paths, nothing added. A probe file outside the source tree holds the
one line `#include "HEADER"` and is compiled with them (-fsyntax-only).
  refused: the compile must fail, and fail because HEADER is not found (the include rule), not
           for another reason;
  allowed: the compile must succeed.
With @PROBE.cpp the probe is that file instead (e.g. a board that breaks the board contract),
and a refusal must carry MESSAGE in the compiler's output.
Exit status 0 when the answer is the expected one, 1 otherwise (with the compiler's output).
"""
import json
import os
import shlex
import subprocess
import sys
import tempfile


def module_command(compile_commands, module):
    marker = os.sep + os.path.join("module-checks", module) + os.sep
    with open(compile_commands) as stream:
        entries = json.load(stream)
    for entry in entries:
        if marker in entry["file"]:
            arguments = entry.get("arguments") or shlex.split(entry["command"])
            return arguments, entry["directory"], entry["file"]
    raise SystemExit(f"include_rule_check: {compile_commands} has no header check of module {module} "
                     f"(no file under module-checks/{module}/): is {module} a module (cmake/rths_module.cmake)?")


def probe_arguments(arguments, checked_file, probe):
    result = []
    skip = False
    for argument in arguments:
        if skip:
            skip = False
            continue
        if argument in ("-o", "-MF", "-MT", "-MQ"):
            skip = True
            continue
        if argument in ("-c", "-MD", "-MMD") or argument == checked_file:
            continue
        result.append(argument)
    return result + ["-fsyntax-only", probe]


def main():
    if len(sys.argv) not in (5, 6) or sys.argv[4] not in ("refused", "allowed"):
        raise SystemExit(__doc__)
    compile_commands, module, header, expected = sys.argv[1:5]
    message = sys.argv[5] if len(sys.argv) == 6 else None
    probe_text = f'#include "{header}"\n'
    if header.startswith("@"):
        with open(header[1:]) as stream:
            probe_text = stream.read()
        header = os.path.basename(header[1:])
        if message is None:
            raise SystemExit("include_rule_check: a probe file needs the MESSAGE its refusal must carry")
    arguments, directory, checked_file = module_command(compile_commands, module)
    with tempfile.TemporaryDirectory() as work:
        probe = os.path.join(work, "probe.cpp")
        with open(probe, "w") as stream:
            stream.write(probe_text)
        command = probe_arguments(arguments, checked_file, probe)
        run = subprocess.run(command, cwd=directory, capture_output=True, text=True)
    output = run.stdout + run.stderr
    if message is None:
        refused_for_the_rule = f"{header}: No such file or directory" in output
    else:
        refused_for_the_rule = message in output
    print(f"{module} compiling {header}: compiler exit status {run.returncode}"
          + (" (refused for the rule)" if refused_for_the_rule else ""))
    if expected == "refused":
        if run.returncode != 0 and refused_for_the_rule:
            print("refused, as the dependency rules require")
            return 0
        print(f"expected a refusal ({message or 'not found'}) with {module}'s include paths:\n{output}")
        return 1
    if run.returncode == 0:
        print("allowed, as the dependency rules require")
        return 0
    print(f"expected the include to compile with {module}'s include paths:\n{output}")
    return 1


if __name__ == "__main__":
    sys.exit(main())
