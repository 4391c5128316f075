// Sessions, snapshot by snapshot (a teaching session stores each as it is taken) or whole (one
// built outside the engine: learn-image, an experiment's databases).
#include "core/db/object_database.h"
#include "core/db/object_database_statements.h"
#include "core/db/row_codec.h"
#include "core/db/statement.h"
#include "core/error.h"
#include "core/teach/descriptor.h"


namespace heft::db {

using namespace rows;

int64_t ObjectDatabase::openSessionRow(SessionKind kind, const std::string& objectName, const std::string& source,
                                       const std::string& parametersJson) {
    if ((kind == SessionKind::ArmTraining) != objectName.empty())
        throw Error(kind == SessionKind::ArmTraining ? "an arm-training session has no object"
                                                     : "a teaching session needs an object name");
    auto s = st_->insertSession.use();
    s.bind(1, sessionKindName(kind));
    if (objectName.empty()) s.bindNull(2);
    else s.bind(2, ensureObject(objectName, "", nowIso8601()));
    s.bind(3, source).bind(4, parametersJson).bind(5, nowIso8601()).bindNull(6).bind(7, int64_t(0)).bind(8, 0.0);
    s.run();
    return db_->lastInsertId();
}

void ObjectDatabase::closeSessionRow(int64_t sessionId, int64_t frames, double frameRate_hz, OtherSessions others) {
    auto q = st_->sessionById.use();
    q.bind(1, sessionId);
    if (!q.step()) throw Error(path_ + ": no session " + std::to_string(sessionId));
    const std::string kind = q.text(0);
    std::optional<int64_t> objectId;
    if (!q.isNull(1)) objectId = q.integer(1);
    q.reset();
    st_->endSession.bind(1, nowIso8601()).bind(2, frames).bind(3, frameRate_hz).bind(4, sessionId).run();
    if (others == OtherSessions::Replace && objectId) st_->deleteOtherSessions.bind(1, *objectId).bind(2, sessionId).run();
    if (others == OtherSessions::Join && objectId)
        Statement(db_.get(), "UPDATE sessions SET ended = ? WHERE object_id = ? AND ended IS NULL AND id <> ?")
            .bind(1, nowIso8601()).bind(2, *objectId).bind(3, sessionId).run();
    if (kind == "arm_training") st_->setMeta.bind(1, "arm_session").bind(2, std::to_string(sessionId)).run();
}

int64_t ObjectDatabase::beginSession(SessionKind kind, const std::string& objectName, const std::string& source,
                                     const std::string& parametersJson) {
    Transaction t(*this);
    const int64_t id = openSessionRow(kind, objectName, source, parametersJson);
    t.commit();
    return id;
}

int64_t ObjectDatabase::addSnapshot(int64_t sessionId, const Snapshot& snap) {
    Transaction t(*this);
    auto q = st_->sessionById.use();
    q.bind(1, sessionId);
    bool exists = q.step();
    q.reset();
    if (!exists)
        throw Error(path_ + ": session " + std::to_string(sessionId) +
                    " is gone: another teaching of the same object finished first and replaced it; teach again");
    int64_t id = insertSnapshot(sessionId, snap);
    t.commit();
    return id;
}

void ObjectDatabase::describeSession(int64_t sessionId, const std::string& source) {
    Transaction t(*this);
    Statement update(db_.get(), "UPDATE sessions SET source = ? WHERE id = ?");
    update.bind(1, source).bind(2, sessionId).run();
    if (db_->changes() != 1) throw Error(path_ + ": no session " + std::to_string(sessionId));
    t.commit();
}

void ObjectDatabase::endSession(int64_t sessionId, int64_t frames, double frameRate_hz, OtherSessions others) {
    Transaction t(*this);
    closeSessionRow(sessionId, frames, frameRate_hz, others);
    t.commit();
}

int64_t ObjectDatabase::storeSession(const StoredSession& s, const std::vector<Snapshot>& snapshots, OtherSessions others) {
    Transaction t(*this);
    const int64_t id = openSessionRow(s.kind, s.object, s.source, s.parameters);
    for (const Snapshot& snap : snapshots) insertSnapshot(id, snap);
    closeSessionRow(id, s.frames, s.frameRate_hz, others);
    t.commit();
    return id;
}

void ObjectDatabase::storeSessions(const std::vector<SessionToStore>& sessions, OtherSessions others) {
    Transaction t(*this);
    for (const SessionToStore& s : sessions) {
        const int64_t id = openSessionRow(s.session.kind, s.session.object, s.session.source, s.session.parameters);
        for (const Snapshot& snap : s.snapshots) insertSnapshot(id, snap);
        closeSessionRow(id, s.session.frames, s.session.frameRate_hz, others);
    }
    t.commit();
}

int64_t ObjectDatabase::insertSnapshot(int64_t sessionId, const Snapshot& snap) {
    if (snap.descriptors.rows != int(snap.features.size()) ||
        (snap.descriptors.rows > 0 && (snap.descriptors.type() != CV_32F || snap.descriptors.cols != kSiftDescriptorSize)))
        throw Error("snapshot " + std::to_string(snap.number) + ": descriptors do not match its features");
    if (!std::isfinite(snap.time_s) || snap.number < 0 || snap.frame < 0)
        throw Error("snapshot " + std::to_string(snap.number) + ": its time (" + std::to_string(snap.time_s) +
                    " s), number or frame is not valid (finite, non-negative)");
    for (const auto& sf : snap.features)
        if (!std::isfinite(sf.feature.left.pt.x) || !std::isfinite(sf.feature.left.pt.y) || !std::isfinite(sf.feature.left.size))
            throw Error("snapshot " + std::to_string(snap.number) + ": a feature's image position or size is not finite");
    st_->insertSnapshot.bind(1, sessionId).bind(2, int64_t(snap.number)).bind(3, snap.frame).bind(4, snap.time_s)
        .bind(5, int64_t(snap.imageSize.width)).bind(6, int64_t(snap.imageSize.height)).run();
    int64_t snapshotId = db_->lastInsertId();
    if (!snap.imageJpeg.empty())
        st_->insertImage.bind(1, snapshotId).bindBlob(2, snap.imageJpeg.data(), snap.imageJpeg.size()).run();
    if (snap.cameraFromGripper) {
        const Eigen::Vector3d t = snap.cameraFromGripper->translation();
        const Eigen::Quaterniond q(snap.cameraFromGripper->linear());
        if (!t.allFinite() || !q.coeffs().allFinite())
            throw Error("snapshot " + std::to_string(snap.number) + ": its gripper pose is not finite");
        st_->insertPose.bind(1, snapshotId).bind(2, t.x()).bind(3, t.y()).bind(4, t.z()).bind(5, q.w()).bind(6, q.x())
            .bind(7, q.y()).bind(8, q.z()).run();
    }
    auto f = st_->insertFeature.use();
    for (size_t i = 0; i < snap.features.size(); ++i) {
        const SnapshotFeature& sf = snap.features[i];
        const StereoFeature& p = sf.feature;
        auto finite = [](double v) { return std::isfinite(v) ? std::optional<double>(v) : std::nullopt; };
        bool hasRight = std::isfinite(p.position_m.z());
        std::vector<uint8_t> d = encodeDescriptor(snap.descriptors.ptr<float>(int(i)), kSiftDescriptorSize);
        f.bind(1, snapshotId).bind(2, int64_t(i)).bind(3, int64_t(sf.label)).bind(4, sf.trajectoryId);
        f.bind(5, double(p.left.pt.x)).bind(6, double(p.left.pt.y));
        if (hasRight) f.bind(7, double(p.xRight)).bind(8, double(p.right.pt.y));
        else f.bindNull(7).bindNull(8);
        f.bind(9, double(p.left.size)).bind(10, double(p.left.angle)).bind(11, int64_t(p.left.octave));
        f.bind(12, double(p.left.response));
        f.bind(13, finite(p.position_m.x())).bind(14, finite(p.position_m.y())).bind(15, finite(p.position_m.z()));
        f.bind(16, int64_t(flagsOf(sf))).bind(17, finite(sf.armRatio)).bind(18, finite(sf.pathDistance_m));
        f.bind(19, int64_t(sf.pathFrames)).bind(20, int64_t(sf.trajectoryArmVotes)).bind(21, int64_t(sf.trajectoryVotes));
        f.bindBlob(22, d.data(), d.size()).bind(23, int64_t(kSiftDescriptorSize));
        f.run();
    }
    return snapshotId;
}

std::vector<Snapshot> ObjectDatabase::snapshotsOf(int64_t sessionId) const {
    std::vector<Snapshot> out;
    // Two statements interleave (snapshots, then each one's features): read the snapshots first.
    auto s = st_->snapshotsOf.use();
    s.bind(1, sessionId);
    // Columns by name (the SELECT is in object_database_statements.h).
    const int cId = s.column("id"), cNumber = s.column("number"), cFrame = s.column("frame"), cTime = s.column("time_s");
    const int cWidth = s.column("image_width"), cHeight = s.column("image_height"), cJpeg = s.column("jpeg");
    const int cPose = s.column("x_m");
    while (s.step()) {
        Snapshot snap;
        if (!s.isNull(cPose)) snap.cameraFromGripper = poseFrom(s, cPose);
        snap.id = s.integer(cId), snap.number = int(s.integer(cNumber)), snap.frame = s.integer(cFrame);
        snap.time_s = s.real(cTime);
        snap.imageSize = cv::Size(int(s.integer(cWidth)), int(s.integer(cHeight)));
        if (!s.isNull(cJpeg)) {
            size_t bytes = 0;
            const auto* b = static_cast<const unsigned char*>(s.blob(cJpeg, &bytes));
            snap.imageJpeg.assign(b, b + bytes);
        }
        out.push_back(std::move(snap));
    }
    s.reset();
    auto f = st_->featuresOf.use();
    const int cOrdinal = f.column("ordinal"), cLabel = f.column("label"), cTrajectory = f.column("trajectory");
    const int cLx = f.column("left_x");
    const int cLy = f.column("left_y"), cRx = f.column("right_x"), cRy = f.column("right_y"), cSize = f.column("size");
    const int cAngle = f.column("angle"), cOctave = f.column("octave"), cResponse = f.column("response");
    const int cX = f.column("x"), cY = f.column("y"), cZ = f.column("z"), cFlags = f.column("flags");
    const int cArmRatio = f.column("arm_ratio"), cPathDistance = f.column("path_distance_m");
    const int cPathFrames = f.column("path_frames"), cArmVotes = f.column("trajectory_arm_votes");
    const int cVotes = f.column("trajectory_votes"), cDescriptor = f.column("descriptor"), cLength = f.column("descriptor_len");
    for (auto& snap : out) {
        f.bind(1, snap.id);
        std::vector<std::vector<float>> rows;
        while (f.step()) {
            SnapshotFeature sf;
            sf.label = FeatureLabel(f.integer(cLabel));
            sf.trajectoryId = f.integer(cTrajectory);
            StereoFeature& p = sf.feature;
            p.left = cv::KeyPoint(float(f.real(cLx)), float(f.real(cLy)), float(f.real(cSize)), float(f.real(cAngle)),
                                  float(f.real(cResponse)), int(f.integer(cOctave)));
            p.right = p.left;
            if (!f.isNull(cRx)) p.xRight = float(f.real(cRx)), p.right.pt = {p.xRight, float(f.real(cRy))};
            auto orNan = [&](int c) { return f.isNull(c) ? double(NAN) : f.real(c); };
            p.position_m = Eigen::Vector3d(orNan(cX), orNan(cY), orNan(cZ));
            setFlags(sf, int(f.integer(cFlags)));
            sf.armRatio = float(orNan(cArmRatio)), sf.pathDistance_m = float(orNan(cPathDistance));
            sf.pathFrames = int16_t(f.integer(cPathFrames)), sf.trajectoryArmVotes = int16_t(f.integer(cArmVotes));
            sf.trajectoryVotes = int16_t(f.integer(cVotes));
            size_t bytes = 0;
            const void* blob = f.blob(cDescriptor, &bytes);
            int n = int(f.integer(cLength));
            if (!descriptorBlobFits(n, bytes))
                throwDescriptorBlob(path_ + ": snapshot " + std::to_string(snap.id) + ", feature " +
                                        std::to_string(f.integer(cOrdinal)),
                                    n, bytes);
            std::vector<float> row(static_cast<size_t>(n));
            decodeDescriptor(blob, bytes, n, row.data());
            rows.push_back(std::move(row));
            snap.features.push_back(sf);
        }
        f.reset();
        snap.descriptors.create(int(rows.size()), kSiftDescriptorSize, CV_32F);
        for (size_t i = 0; i < rows.size(); ++i)
            std::copy(rows[i].begin(), rows[i].end(), snap.descriptors.ptr<float>(int(i)));
    }
    return out;
}

}  // namespace heft::db
