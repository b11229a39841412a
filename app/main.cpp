// sgfusion: the one executable. Subcommands are in *_command.cpp; this file turns every failure
// into a one-line message and a documented exit status (docs/ERRORS.md).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>

#include "app/command.h"
#include "app/version.h"
#include "engine/core/error.h"
#include "engine/core/interrupt.h"

namespace {

int Fail(sgf::ExitCode code, const std::string& message) {
    std::fprintf(stderr, "sgfusion: error: %s\n", message.c_str());
    return static_cast<int>(code);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"SceneGraphFusion: incremental 3D scene graphs from RGB-D sequences", "sgfusion"};
    app.set_version_flag("--version", std::string("sgfusion ") + sgf::app::kVersion);
    app.require_subcommand(1);
    sgf::app::CommandRun run;
    sgf::app::RegisterInfoCommand(app, run);
    sgf::app::RegisterSnapshotCommand(app, run);
    sgf::app::RegisterRunCommand(app, run);
    sgf::app::RegisterBenchCommand(app, run);
    sgf::app::RegisterSynthCommand(app, run);
    sgf::app::RegisterEvalCommand(app, run);
    sgf::app::RegisterTrainCommand(app, run);
    sgf::app::RegisterExportCommand(app, run);
    sgf::app::RegisterViewCommand(app, run);
    sgf::app::SetInvocation(argc, argv);

    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::string message = e.what();
        if (message.empty()) message = "bad command line";
        return Fail(sgf::ExitCode::kUsage, message + " (see sgfusion --help)");
    }
    try {
        return run ? run() : 0;
    } catch (const sgf::Interrupted& e) {
        return Fail(sgf::ExitCode::kInterrupted, e.what());
    } catch (const sgf::app::UsageError& e) {
        return Fail(sgf::ExitCode::kUsage, e.what());
    } catch (const sgf::InputError& e) {
        return Fail(sgf::ExitCode::kBadInput, e.what());
    } catch (const sgf::OutputError& e) {
        return Fail(sgf::ExitCode::kOutputError, e.what());
    } catch (const std::exception& e) {
        return Fail(sgf::ExitCode::kFailure, e.what());
    }
}
