#pragma once
/// Scripted viewer sessions (`sgfusion view --script FILE`): one command per line, `#` starts a
/// comment. Commands:
///   play | pause | step N | seek FRAME | wait N (engine frames) | wait Nms | wait idle
///   mode MODE | select node ID | select largest | select none | select edge FROM TO
///   threshold P | same-part on|off | back-faces show|hide (the "hide back faces" box)
///   camera reset|follow|zoom F|orbit DYAW_DEG DPITCH_DEG
///   export gltf|json|view|window (the export buttons, into --export-dir)
///   screenshot FILE.png [window|view] | dump-selection FILE.json | dump-stats FILE.json | quit

#include <string>
#include <vector>

namespace sgf::ui {

/// One parsed line.
struct ScriptCommand {
    std::string name;               ///< the command word
    std::vector<std::string> args;  ///< its arguments
    int line = 0;                   ///< 1-based line in the file
};

/// Reads and checks `path`. Throws InputError "FILE:LINE" with the reason (unknown command,
/// wrong arguments) or naming the file when it cannot be read.
std::vector<ScriptCommand> ParseScript(const std::string& path);

}  // namespace sgf::ui
