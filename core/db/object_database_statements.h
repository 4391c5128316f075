#pragma once
// Inside the object database: the prepared statements it owns (one set per connection) and its
// transaction guard. Only the database's own .cpp files include this.
#include "core/db/object_database.h"
#include "core/db/statement.h"

namespace heft::db {

struct ObjectDatabase::Statements {
    Statements(SqlConnection* db)
        : getMeta(db, "SELECT value FROM meta WHERE key = ?"),
          setMeta(db, "INSERT INTO meta(key, value) VALUES(?, ?) ON CONFLICT(key) DO UPDATE SET value = excluded.value"),
          bumpRevision(db, "INSERT INTO meta(key, value) VALUES('revision', '1') ON CONFLICT(key) DO UPDATE SET "
                           "value = CAST(meta.value AS INTEGER) + 1"),
          giveId(db, "INSERT INTO meta(key, value) VALUES('database_id', ?) ON CONFLICT(key) DO NOTHING"),
          lastIds(db, "SELECT (SELECT max(id) FROM snapshots), (SELECT max(id) FROM features)"),
          objects(db, "SELECT id, name, notes, created FROM objects ORDER BY id"),
          objectByName(db, "SELECT id, name, notes, created FROM objects WHERE name = ?"),
          insertObject(db, "INSERT INTO objects(name, notes, created) VALUES(?, ?, ?)"),
          renameObject(db, "UPDATE objects SET name = ? WHERE name = ?"),
          deleteObject(db, "DELETE FROM objects WHERE name = ?"),
          taught(db, "SELECT count(*) FROM sessions s JOIN objects o ON s.object_id = o.id WHERE o.name = ? AND "
                     "s.ended IS NOT NULL"),
          insertSession(db, "INSERT INTO sessions(kind, object_id, source, parameters, started, ended, frames, "
                            "frame_rate_hz) VALUES(?, ?, ?, ?, ?, ?, ?, ?)"),
          endSession(db, "UPDATE sessions SET ended = ?, frames = ?, frame_rate_hz = ? WHERE id = ?"),
          sessionById(db, "SELECT kind, object_id FROM sessions WHERE id = ?"),
          deleteOtherSessions(db, "DELETE FROM sessions WHERE object_id = ? AND id <> ?"),
          sessions(db, "SELECT s.id, s.kind, coalesce(o.name, '') AS object, s.source, s.parameters, s.started, "
                       "coalesce(s.ended, '') AS ended, s.frames, s.frame_rate_hz FROM sessions s LEFT JOIN objects o "
                       "ON s.object_id = o.id ORDER BY s.id"),
          insertSnapshot(db, "INSERT INTO snapshots(session_id, number, frame, time_s, image_width, image_height) "
                             "VALUES(?, ?, ?, ?, ?, ?)"),
          insertFeature(db, "INSERT INTO features(snapshot_id, ordinal, label, trajectory, left_x, left_y, right_x, "
                            "right_y, size, angle, octave, response, x, y, z, flags, arm_ratio, path_distance_m, "
                            "path_frames, trajectory_arm_votes, trajectory_votes, descriptor, descriptor_len) "
                            "VALUES(?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?,?)"),
          insertImage(db, "INSERT INTO snapshot_images(snapshot_id, jpeg) VALUES(?, ?)"),
          insertPose(db, "INSERT INTO snapshot_poses(snapshot_id, x_m, y_m, z_m, qw, qx, qy, qz) VALUES(?,?,?,?,?,?,?,?)"),
          snapshotsOf(db, "SELECT s.id, s.number, s.frame, s.time_s, s.image_width, s.image_height, i.jpeg AS jpeg, "
                          "p.x_m, p.y_m, p.z_m, p.qw, p.qx, p.qy, p.qz FROM snapshots s LEFT JOIN snapshot_images i "
                          "ON i.snapshot_id = s.id LEFT JOIN snapshot_poses p ON p.snapshot_id = s.id WHERE "
                          "s.session_id = ? ORDER BY s.number"),
          objectPoses(db, "SELECT p.snapshot_id, p.x_m, p.y_m, p.z_m, p.qw, p.qx, p.qy, p.qz FROM snapshot_poses p "
                          "JOIN snapshots s ON p.snapshot_id = s.id JOIN sessions se ON s.session_id = se.id WHERE "
                          "se.ended IS NOT NULL AND se.kind IN ('object_teaching', 'image', 'manual')"),
          imageViewPictures(db, "SELECT i.snapshot_id, i.jpeg FROM snapshot_images i JOIN snapshots s ON i.snapshot_id = s.id "
                                "JOIN sessions se ON s.session_id = se.id WHERE se.ended IS NOT NULL AND se.kind = 'image'"),
          snapshotImage(db, "SELECT jpeg FROM snapshot_images WHERE snapshot_id = ?"),
          snapshotSession(db, "SELECT session_id, number FROM snapshots WHERE id = ?"),
          deleteSnapshot(db, "DELETE FROM snapshots WHERE id = ?"),
          // Two steps keep (session_id, number) unique at every row: negate, then shift down.
          negateLater(db, "UPDATE snapshots SET number = -number WHERE session_id = ? AND number > ?"),
          shiftDown(db, "UPDATE snapshots SET number = -number - 1 WHERE session_id = ? AND number < 0"),
          featuresOf(db, "SELECT ordinal, label, trajectory, left_x, left_y, right_x, right_y, size, angle, octave, "
                         "response, x, y, z, flags, arm_ratio, path_distance_m, path_frames, trajectory_arm_votes, "
                         "trajectory_votes, descriptor, descriptor_len FROM features WHERE snapshot_id = ? ORDER BY "
                         "ordinal"),
          updateLabel(db, "UPDATE features SET label = ?, flags = ? WHERE snapshot_id = ? AND ordinal = ?"),
          objectFeatures(db, "SELECT o.id AS object_id, o.name AS object, s.id AS snapshot_id, s.image_width, "
                             "s.image_height, f.left_x, f.left_y, f.x, f.y, f.z, f.descriptor, f.descriptor_len, "
                             "se.id AS session_id, f.trajectory, f.size FROM features f JOIN snapshots s ON f.snapshot_id = "
                             "s.id JOIN sessions se ON s.session_id = se.id JOIN objects o ON se.object_id = o.id "
                             "WHERE f.label = 1 AND se.ended IS NOT NULL AND se.kind IN ('object_teaching', 'image', "
                             "'manual') ORDER BY o.id, s.id, f.ordinal"),
          insertTestImage(db, "INSERT INTO test_images(name, source, left_png, right_png, calibration, width, height, "
                              "created) VALUES(?, ?, ?, ?, ?, ?, ?, ?)"),
          setLabels(db, "INSERT INTO test_labels(image_id, mask_png, classes, labelled_by, updated) VALUES(?, ?, ?, "
                        "?, ?) ON CONFLICT(image_id) DO UPDATE SET mask_png = excluded.mask_png, classes = "
                        "excluded.classes, labelled_by = excluded.labelled_by, updated = excluded.updated"),
          testImages(db, "SELECT t.id, t.name, t.source, t.left_png, t.right_png, t.calibration, l.mask_png, "
                         "coalesce(l.classes, '{}') AS classes, coalesce(l.labelled_by, '') AS labelled_by FROM "
                         "test_images t LEFT JOIN test_labels l ON l.image_id = t.id ORDER BY t.id"),
          testImageNames(db, "SELECT id, name, source, '' AS left_png, '' AS right_png, calibration, NULL AS mask_png, "
                             "'{}' AS classes, '' AS labelled_by FROM test_images ORDER BY id"),
          testImageByName(db, "SELECT id FROM test_images WHERE name = ?"),
          insertExperiment(db, "INSERT INTO experiments(name, created, parameters, result) VALUES(?, ?, ?, ?)"),
          experiments(db, "SELECT id, name, created, parameters, result FROM experiments ORDER BY id"),
          insertRgbdView(db, "INSERT INTO rgbd_views(object_id, created, source, orientation, keypoints, gray, color, "
                             "x_m, y_m, z_m, jpeg) VALUES(?, ?, ?, ?, ?, ?, ?, ?, ?, ?, ?)"),
          rgbdViews(db, "SELECT v.id, o.name AS object, v.created, v.source, v.orientation, v.keypoints, v.gray, v.color, v.x_m, "
                        "v.y_m, v.z_m, v.jpeg FROM rgbd_views v JOIN objects o ON o.id = v.object_id ORDER BY v.id") {}

    Statement getMeta, setMeta, bumpRevision, giveId, lastIds;
    Statement objects, objectByName, insertObject, renameObject, deleteObject, taught;
    Statement insertSession, endSession, sessionById, deleteOtherSessions, sessions;
    Statement insertSnapshot, insertFeature, insertImage, insertPose, snapshotsOf, objectPoses, imageViewPictures, snapshotImage;
    Statement snapshotSession;
    Statement deleteSnapshot, negateLater, shiftDown, featuresOf, updateLabel, objectFeatures;
    Statement insertTestImage, setLabels, testImages, testImageNames, testImageByName;
    Statement insertExperiment, experiments;
    Statement insertRgbdView, rgbdViews;
};

// BEGIN IMMEDIATE ... COMMIT, rolled back when the scope is left by an exception.
class ObjectDatabase::Transaction {
public:
    explicit Transaction(ObjectDatabase& db) : db_(db) { db_.db_->beginWrite(); }
    ~Transaction() {
        if (!done_) db_.db_->rollback();
    }
    void commit() {
        db_.bumpRevision();
        db_.db_->commit();
        done_ = true;
    }

private:
    ObjectDatabase& db_;
    bool done_ = false;
};

}  // namespace heft::db
