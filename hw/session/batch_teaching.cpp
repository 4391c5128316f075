#include "hw/session/batch_teaching.h"

#include "core/db/object_database.h"

namespace heft::hw {

TaughtBatch teachAll(const Settings& settings, const BatchTeaching& batch, const std::vector<BatchObject>& objects,
                     const BatchHooks& hooks) {
    auto run = [&](TeachingSession& session) {
        if (hooks.run) return hooks.run(session);
        return batch.database ? session.runInto(*batch.database) : session.run();
    };
    int sessions = 0;
    auto before = [&] {
        if (hooks.before) hooks.before(sessions);
        ++sessions;
    };
    TaughtBatch out;
    TeachingRequest armRequest;
    armRequest.kind = SessionKind::ArmTraining;
    armRequest.maxSnapshots = batch.maxSnapshots, armRequest.nativeRate = batch.nativeRate, armRequest.textures = batch.textures;
    armRequest.progressLabel = batch.armLabel;
    {
        TeachingSession session(settings, armRequest);
        before();
        out.arm = run(session);
    }
    out.armFeatures = armFeaturesFrom(out.arm.snapshots, out.arm.source);
    out.armDatabase = std::make_shared<const ArmDatabase>(out.armFeatures, settings.arm);
    for (size_t o = 0; o < objects.size(); ++o) {
        const BatchObject& object = objects[o];
        std::vector<sim::GraspAngles> grasps = object.grasps;
        if (grasps.empty()) grasps.push_back({object.sim.grasp_yaw_deg, object.sim.grasp_pitch_deg});
        out.objects.emplace_back();
        for (size_t g = 0; g < grasps.size(); ++g) {
            TeachingRequest request;
            request.kind = SessionKind::ObjectTeaching;
            request.object = object.name;
            request.sim = object.sim;
            request.sim->grasp_yaw_deg = grasps[g].yaw_deg, request.sim->grasp_pitch_deg = grasps[g].pitch_deg;
            request.arm = out.armDatabase;  // in memory; runInto reads the database's
            request.maxSnapshots = batch.maxSnapshots, request.nativeRate = batch.nativeRate;
            request.scoreWithTruth = batch.scoreWithTruth, request.textures = batch.textures;
            request.resume = batch.database && g > 0;  // a later grasp joins the object (heft teach --resume)
            if (batch.label) request.progressLabel = batch.label(o, g);
            TeachingSession session(settings, request);
            before();
            out.objects.back().push_back(run(session));
        }
    }
    return out;
}

}  // namespace heft::hw
