#include "tests/ui/viewer_scene.h"

#include <filesystem>
#include <string>
#include <system_error>

#include <unistd.h>

#include <gtest/gtest.h>

#include "engine/gnn/model.h"
#include "engine/io/frame_source.h"
#include "engine/pipeline/pipeline.h"
#include "engine/pipeline/run_outputs.h"
#include "engine/synth/dataset_writer.h"
#include "engine/synth/scene.h"
#include "tests/support/gl_fixture.h"
#include "ui/engine_worker.h"

namespace sgf::testing {

namespace {

// The scene is generated once per build of this test program and then shared by its processes:
// the folder name carries the program's modification time, so a scene written by another build
// (an older or patched generator) is never taken for this one's.
std::string BuildStamp() {
    std::error_code ec;
    const auto t = std::filesystem::last_write_time("/proc/self/exe", ec);
    if (ec) return "unknown";
    return std::to_string(static_cast<unsigned long long>(t.time_since_epoch().count()));
}

}  // namespace

const std::string& ViewerTestScenePath() {
    static const std::string path = [] {
        const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) /
                                          ("sgf-viewer-scene-" + BuildStamp()) / "scene_0000";
        if (!synth::IsFinishedScene(dir.string())) {
            // ctest runs the tests of this program in parallel processes, which may all find no
            // scene: each writes its own in a folder of its own and renames it into place. The
            // rename is atomic, so the shared folder is either absent or finished; a process
            // that loses the race uses the winner's scene (the same bytes).
            const std::filesystem::path staging =
                dir.parent_path() / (".staging-" + std::to_string(::getpid()));
            std::filesystem::remove_all(staging);
            std::filesystem::create_directories(staging);
            synth::CaptureParams params;
            params.width = 320;
            params.height = 240;
            params.trajectory.frames = 60;
            const synth::SceneIdentity id{"scene_0000", 3, 0, synth::SceneSeed(3, 0)};
            std::string error;
            auto context = render::CreateOsMesaContext({}, &error);
            SGF_ASSERT(context != nullptr);
            render::Renderer renderer(*context);
            synth::WriteSceneFolder(
                synth::GenerateScene(synth::DatasetSceneParams(params, id), id.scene_seed), params,
                id, (staging / "scene_0000").string(), &renderer);
            std::error_code ec;
            std::filesystem::rename(staging / "scene_0000", dir, ec);
            SGF_ASSERT_MSG(!ec || synth::IsFinishedScene(dir.string()),
                           "cannot move the viewer test scene into place");
            std::filesystem::remove_all(staging, ec);
        }
        return dir.string();
    }();
    return path;
}

std::shared_ptr<const pipeline::SceneSnapshot> ViewerTestSnapshot() {
    static const std::shared_ptr<const pipeline::SceneSnapshot> snap = [] {
        auto source = io::OpenFrameSource(ViewerTestScenePath());
        pipeline::Pipeline pipe;
        pipeline::SnapshotContext ctx;
        ctx.total_frames = source->Size();
        RgbdFrame last;
        for (std::size_t i = 0; i < source->Size(); ++i) {
            last = source->Read(i);
            pipe.Step(last);
            ctx.trajectory.push_back(last.T_camera_to_world);
        }
        ctx.frame = static_cast<int>(source->Size()) - 1;
        ctx.last_frame = &last;
        ctx.predicted_frame = ctx.frame;
        const gnn::Model model =
            gnn::Model::Load(std::string(SGF_SOURCE_DIR) + "/assets/models/sgfusion.pt");
        const pipeline::GraphPredictions p =
            pipeline::PredictGraph(pipe.map(), pipe.graph(), model);
        std::shared_ptr<pipeline::SceneSnapshot> s = pipeline::MakeSceneSnapshot(pipe, &p, ctx);
        ui::AddGraphLayout(*s);
        return s;
    }();
    return snap;
}

}  // namespace sgf::testing
