#include "core/db/schema.h"

#include "core/db/postgres_connection.h"

namespace heft::db {

namespace {

// Version 1: the teaching results. Features belong to snapshots, snapshots to sessions, object
// sessions to objects; deleting an object deletes all of it. The arm feature database is the
// arm-training session named by meta 'arm_session'.
constexpr std::string_view kV1 = R"sql(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE objects(
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE CHECK(length(name) > 0),
  notes TEXT NOT NULL DEFAULT '',
  created TEXT NOT NULL);
CREATE TABLE sessions(
  id INTEGER PRIMARY KEY,
  kind TEXT NOT NULL CHECK(kind IN ('arm_training', 'object_teaching', 'image', 'manual', 'test')),
  object_id INTEGER REFERENCES objects(id) ON DELETE CASCADE,
  source TEXT NOT NULL DEFAULT '',
  parameters TEXT NOT NULL DEFAULT '{}',
  started TEXT NOT NULL,
  ended TEXT,
  frames INTEGER NOT NULL DEFAULT 0,
  frame_rate_hz REAL NOT NULL DEFAULT 0,
  CHECK((kind = 'arm_training') = (object_id IS NULL) OR kind = 'test'));
CREATE INDEX sessions_object ON sessions(object_id);
CREATE TABLE snapshots(
  id INTEGER PRIMARY KEY,
  session_id INTEGER NOT NULL REFERENCES sessions(id) ON DELETE CASCADE,
  number INTEGER NOT NULL,
  frame INTEGER NOT NULL,
  time_s REAL NOT NULL,
  image_width INTEGER NOT NULL DEFAULT 0,
  image_height INTEGER NOT NULL DEFAULT 0,
  UNIQUE(session_id, number));
CREATE TABLE features(
  id INTEGER PRIMARY KEY,
  snapshot_id INTEGER NOT NULL REFERENCES snapshots(id) ON DELETE CASCADE,
  ordinal INTEGER NOT NULL,
  label INTEGER NOT NULL CHECK(label IN (0, 1, 2)),
  trajectory INTEGER NOT NULL DEFAULT 0,
  left_x REAL NOT NULL, left_y REAL NOT NULL, right_x REAL, right_y REAL,
  size REAL NOT NULL, angle REAL NOT NULL, octave INTEGER NOT NULL, response REAL NOT NULL,
  x REAL, y REAL, z REAL,
  flags INTEGER NOT NULL DEFAULT 0,
  arm_ratio REAL, path_distance_m REAL, path_frames INTEGER NOT NULL DEFAULT 0,
  trajectory_arm_votes INTEGER NOT NULL DEFAULT 0, trajectory_votes INTEGER NOT NULL DEFAULT 0,
  descriptor BLOB NOT NULL,
  descriptor_len INTEGER NOT NULL CHECK(length(descriptor) IN (descriptor_len, 4 * descriptor_len)),
  UNIQUE(snapshot_id, ordinal));
)sql";

// Version 2: test sets with their ground-truth labels (the labelling tool's output) and the
// results of experiments.
constexpr std::string_view kV2 = R"sql(
CREATE TABLE test_images(
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL UNIQUE,
  source TEXT NOT NULL DEFAULT '',
  left_png BLOB NOT NULL,
  right_png BLOB,
  calibration TEXT NOT NULL DEFAULT '',
  width INTEGER NOT NULL,
  height INTEGER NOT NULL,
  created TEXT NOT NULL);
CREATE TABLE test_labels(
  image_id INTEGER PRIMARY KEY REFERENCES test_images(id) ON DELETE CASCADE,
  mask_png BLOB NOT NULL,
  classes TEXT NOT NULL,
  labelled_by TEXT NOT NULL DEFAULT '',
  updated TEXT NOT NULL);
CREATE TABLE experiments(
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL,
  created TEXT NOT NULL,
  parameters TEXT NOT NULL DEFAULT '{}',
  result TEXT NOT NULL);
)sql";

}  // namespace

// Version 3: the left image of each snapshot (JPEG), for the operator's review and thumbnails.
constexpr std::string_view kV3 = R"sql(
CREATE TABLE snapshot_images(
  snapshot_id INTEGER PRIMARY KEY REFERENCES snapshots(id) ON DELETE CASCADE,
  jpeg BLOB NOT NULL CHECK(length(jpeg) > 0));
)sql";

// Version 4: objects learned by RGB-D extraction (paper 2): each view's Gray-SIFT and CyColor
// descriptors (float32 rows), the orientation scheme they were computed with, the object's 3D
// position, and the masked image it was learned from.
constexpr std::string_view kV4 = R"sql(
CREATE TABLE rgbd_views(
  id INTEGER PRIMARY KEY,
  object_id INTEGER NOT NULL REFERENCES objects(id) ON DELETE CASCADE,
  created TEXT NOT NULL,
  source TEXT NOT NULL,
  orientation TEXT NOT NULL CHECK(orientation IN ('radial', 'local')),
  keypoints INTEGER NOT NULL CHECK(keypoints > 0),
  gray BLOB NOT NULL CHECK(length(gray) = keypoints * 128 * 4),
  color BLOB NOT NULL CHECK(length(color) = keypoints * 32 * 4),
  x_m REAL, y_m REAL, z_m REAL,
  jpeg BLOB);
CREATE INDEX rgbd_views_object ON rgbd_views(object_id);
)sql";

// Version 5: the gripper pose the arm reported at each snapshot, in the left camera frame
// (X_camera = R(q) X_gripper + t): it places the snapshot's features in the held object's own
// frame, so that the snapshots of a turning motion make one all-aspect model (issue 22).
// Snapshots of earlier versions, and of sources without an arm pose, have none.
constexpr std::string_view kV5 = R"sql(
CREATE TABLE snapshot_poses(
  snapshot_id INTEGER PRIMARY KEY REFERENCES snapshots(id) ON DELETE CASCADE,
  x_m REAL NOT NULL, y_m REAL NOT NULL, z_m REAL NOT NULL,
  qw REAL NOT NULL, qx REAL NOT NULL, qy REAL NOT NULL, qz REAL NOT NULL,
  CHECK(abs(x_m) < 1e6 AND abs(y_m) < 1e6 AND abs(z_m) < 1e6),
  CHECK(abs(qw * qw + qx * qx + qy * qy + qz * qz - 1) < 1e-3));
)sql";

const std::vector<std::string_view>& migrations() {
    static const std::vector<std::string_view> all{kV1, kV2, kV3, kV4, kV5};
    return all;
}

std::string migrationSql(size_t k, Dialect dialect) {
    const std::string_view sql = migrations().at(k);
    return dialect == Dialect::PostgreSQL ? postgresSchemaSql(sql) : std::string(sql);
}

}  // namespace heft::db
