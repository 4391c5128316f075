#include "app/commands.h"

namespace heft::app {

const std::vector<Command>& commands() {
    static const std::vector<Command> table = {
        {"gui", "[--set name=value ...]", "Open the Heft window (the default with no command)", runGui},
        {"demo", "[--frames N] [--seed S] [--textures DIR] [--json OUT]",
         "The main job on the simulated rig: a short session with stereo features per frame and a summary", runDemo},
        {"stereo-match", "--calib FILE --left L --right R [--mode paper|improved] [--gt-disparity PFM] --json OUT",
         "Algorithm 1 on one stereo pair: SIFT left/right, epipolar matching, triangulation", runStereoMatch},
        {"sim-record", "--frames N --out DIR [--seed S] [--textures DIR] [--scene FILE]",
         "Render a simulated session to a recording folder, with ground truth", runSimRecord},
        {"stereo-eval", "--recording DIR [--mode paper|improved] [--frames N] --json OUT",
         "Algorithm 1 over a recording, scored against its ground truth (2 px rule)", runStereoEval},
        {"stereo-thresholds", "--recording DIR [--frames N] --json OUT",
         "The paper's Figure 3 study: descriptor and orientation distributions and the thresholds they suggest",
         runStereoThresholds},
        {"record", "--source SRC --out DIR [--frames N] [--calib FILE] [--camera-size WxH] [--camera-fps F] [--arm SPEC [--square SIDE [--centre x,y,z] --speed V]] [--arm-training] [--native-rate]",
         "Record any source (sim, euroc:DIR, uvc:DEV, ...) into a recording folder: frames, times, arm states, calibration",
         runRecord},
        {"track-eval", "--source SRC --json OUT [--frames N] [--speed MPS] [--calib FILE]",
         "Stereo features and the trajectory tracker over a source (e.g. euroc:DIR): how long features are kept",
         runTrackEval},
        {"train-arm", "--source sim|recording:DIR --db DB [--seed S] [--snapshots N] [--native-rate] [--textures DIR]",
         "Arm training: the motion with an empty gripper; stores the arm feature database", runTrainArm},
        {"teach", "--source sim|recording:DIR --object NAME --db DB [--seed S] [--snapshots N] [--native-rate] [--replace]",
         "Teach one object: snapshots, arm separation, motion filter; stores its labelled features", runTeach},
        {"experiment", "table1|table2|table3|fig8 [--objects N] [--scenes N] [--out DIR] [--seed S] [--textures DIR] [--snapshots N] [--native-rate] [--features-csv OUT] --json OUT",
         "The paper's Tables 1-3 end to end on the simulated rig, scored against ground truth", runExperiment},
        {"learn-image", "--db DB --name NAME --image I [--mask M] [--replace | --add]",
         "Learn an object from one image (SIFT in the mask, or the whole image)", runLearnImage},
        {"recognize", "--db DB (--image I | --left L --right R --calib C) --json OUT [--draw OUT.png]",
         "Find the learned objects: Lowe matching, then a RANSAC homography (image) or rigid 3D transform (stereo)",
         runRecognize},
        {"compare", "--db A --db B --testset T --json OUT [--csv OUT] [--curve]",
         "Score two databases with the same recognizer on one labelled test set, side by side", runCompare},
        {"labels", "export --db T --out DIR | import --db T --dir DIR | add --db T --image I [--right R] [--name N] | agree --db T --truth T2 [--json OUT] | snapshots --db T --from DB --object NAME [--count 6] | manual --db T --from DB --out M",
         "Test images and their ground-truth labels as PNG masks + JSON; agreement of two labellings", runLabels},
        {"db", "info|check|export|import|merge|migrate|rename|delete DB [...]",
         "The object database: summary, integrity check, JSON export/import, merging databases", runDb},
        {"calibrate", "--images LIST|FOLDER [--board 9x6] [--square 0.025] --out calib.yml [--json OUT] [--ros DIR]",
         "Stereo calibration from chessboard pairs: corners, intrinsics, extrinsics, rectification", runCalibrate},
        {"extract", "--cloud FILE.pcd [--method euclidean|lccp] --json OUT [--labels-out FILE.pcd]",
         "Table-top objects from a point cloud: voxel grid, RANSAC plane, Euclidean clustering (or LCCP)", runExtract},
        {"extract-eval", "--cloud FILE.pcd [--method euclidean|lccp] --json OUT",
         "The extraction scored against the cloud's per-point labels (mOSD): recall50, precision50, IoU", runExtractEval},
        {"arm", "--arm jsonl:HOST:PORT|ur:HOST [--state] [--square SIDE [--centre x,y,z] | --waypoints \"x,y,z;...\"] [--speed V]",
         "Drive a real arm through its driver: limits checked before sending, watchdog, Ctrl-C stops it", runArm},
        {"arm-server", "[--port 7070] [--bind 127.0.0.1]",
         "Serve the simulated arm over Heft's JSON-lines arm protocol (loopback only unless --bind says otherwise)",
         runArmServer},
        {"params", "[--json OUT]", "Every parameter with its default, unit and description", runParams},
        {"paths", "[--json OUT]", "Where Heft finds its resources and keeps databases, recordings and settings", runPaths},
    };
    return table;
}

}  // namespace heft::app
