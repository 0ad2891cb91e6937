#pragma once
// The one JSON document a `--json` command prints on stdout when it fails before (or instead of)
// its result: {"ok": false, "error": {"kind": ..., "message": ...}} (the form `run` and `gripper`
// use). kind: "bad_input" (exit 2, the message names the argument), "configuration" (exit 2, a
// file's key), "device", "internal" (exit 1).
#include <string>

namespace labmm::firmware {

void print_json_error(const std::string& kind, const std::string& message);

}  // namespace labmm::firmware
