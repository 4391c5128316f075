#include "app/commands.h"

#include "app/heft_full.h"
#ifdef HEFT_FULL_BUILD
#include "app/experiment_rgbd.h"
#endif

namespace heft::app {

namespace {

// The RGB-D experiments need PCL: heft-full runs them.
#ifdef HEFT_FULL_BUILD
int experiment(int argc, char** argv) { return runExperiment(argc, argv, {runRgbdExperiment, runRadialShapes}); }
#else
int inHeftFull(const Args&, hw::Settings&) { return runInHeftFull(0, nullptr); }
int experiment(int argc, char** argv) { return runExperiment(argc, argv, {inHeftFull, inHeftFull}); }
#endif

}  // namespace

const std::vector<Command>& commands() {
    static const std::vector<Command> table = {
        {"gui", "[--set name=value ...] [--script FILE] [--screenshot DIR]", "Open the Heft window (the default with no command)", HEFT_IN_FULL(runGui), false},
        {"demo", "[--frames N] [--json OUT]",
         "The main job on the simulated rig: a short session with stereo features per frame and a summary", runDemo},
        {"stereo-match", "--calib FILE --left L --right R [--gt-disparity PFM [--tolerance PX]] --json OUT",
         "Algorithm 1 on one stereo pair: SIFT left/right, epipolar matching, triangulation", runStereoMatch},
        {"sim-record", "--frames N --out DIR",
         "Render a simulated session to a recording folder, with ground truth", runSimRecord},
        {"stereo-eval", "--recording DIR [--frames N] [--tolerance PX] [--incorrect-csv OUT] --json OUT",
         "Algorithm 1 over a recording, scored against its ground truth (2 px rule)", runStereoEval},
        {"stereo-thresholds", "--recording DIR [--frames N] --json OUT",
         "The paper's Figure 3 study: descriptor and orientation distributions and the thresholds they suggest",
         runStereoThresholds},
        {"track-thresholds", "--recording DIR [--frames N] [--max-gap 30] [--gap 3] --json OUT",
         "The paper's Figure 4 study: how a held object's features drift over frames, and the tracker thresholds it suggests",
         runTrackThresholds},
        {"record", "--source SRC --out DIR [--frames N] [--calib FILE] [--fps F] [--camera-size WxH] [--camera-fps F] [--arm SPEC [--square SIDE [--centre x,y,z] --speed V]] [--arm-training] [--native-rate]",
         "Record any source (sim, euroc:DIR, uvc:DEV, ...) into a recording folder: frames, times, arm states, calibration",
         runRecord},
        {"track-eval", "--source SRC --json OUT [--frames N] [--speed MPS] [--calib FILE] [--fps F] [--camera-size WxH] [--camera-fps F]",
         "Stereo features and the trajectory tracker over a source (e.g. euroc:DIR): how long features are kept",
         runTrackEval},
        {"train-arm", "--db DB [--source sim|recording:DIR|CAMERA [--calib FILE] [--camera-fps F] --arm SPEC --hand-eye FILE [--centre x,y,z] [--record DIR]] [--snapshots N] [--native-rate] [--motion square|turn|all-aspect] [--busy-timeout-ms MS]",
         "Arm training: the motion with an empty gripper; stores the arm feature database", runTrainArm},
        {"teach", "--object NAME --db DB [--source sim|recording:DIR|CAMERA [--calib FILE] [--camera-fps F] --arm SPEC --hand-eye FILE [--centre x,y,z] [--record DIR]] [--snapshots N] [--native-rate] [--motion square|turn|all-aspect] [--grasps LIST] [--replace | --resume] [--busy-timeout-ms MS]",
         "Teach one object: snapshots, arm separation, motion filter; stores its labelled features", runTeach},
        {"experiment", "table1|table2|table3|fig8|aspects|rgbd|radial-shapes|live [--objects N] [--snapshots N] [--native-rate] [--features-csv OUT] [--scenes N] [--occlusion F] [--out DIR] [--yaw-step DEG] [--pitches LIST] [--motions LIST] [--grasps LIST] [--turn-interval-frames N] [--views free|held] [--poses N] [--placements N] [--database DB --hand-eye FILE [--max-yaw DEG]] --json OUT",
         "The paper's Tables 1-3 and Figure 8 end to end on the simulated rig, scored against ground truth; aspects: all-aspect teaching recognised from every side", experiment},
        {"learn-image", "--db DB (--name NAME --image I [--mask M] | --images DIR [--chunk 25] [--json OUT]) [--replace | --add]",
         "Learn an object from one image (SIFT in the mask, or the whole image); --images learns every image of a folder "
         "(names from the file names, NAME.mask.png beside an image its mask), refusing and naming the bad ones, and writes "
         "the recognition index once", runLearnImage},
        {"recognize", "--db DB (--image I | --images DIR | --left L --right R --calib C | --source CAMERA [--calib C] [--camera-fps F] [--hand-eye FILE] [--serve PORT] [--serve-buffer-kb K] [--bind 127.0.0.1] [--frames N]) --json OUT [--draw OUT.png|DIR]",
         "Find the learned objects: Lowe matching, then a RANSAC homography (image) or rigid 3D transform (stereo); "
         "--source recognises a stream continuously, --hand-eye adds the arm's base frame, --serve streams JSON lines to TCP clients",
         runRecognize},
        {"recognize-eval", "--db DB (--images DIR --truth TRUTH.json | --testset T) --json OUT [--draw DIR] [--iou 0.5] [--holdout K]",
         "Recognition on photographs scored against outlines (or identity-only truth: corners null): precision and recall over "
         "image x object instance, rejected candidates, timings; --holdout K also scores every K-th product left out",
         runRecognizeEval},
        {"compare", "--db A --db B --testset T --json OUT [--csv OUT] [--curve] [--matches CSV]",
         "Score two databases with the same recognizer on one labelled test set, side by side", runCompare},
        {"labels", "export --db T --out DIR | import --db T --dir DIR | add --db T --image I [--right R] [--name N] | agree --db T --truth T2 [--json OUT] | snapshots --db T --from DB --object NAME [--count 6] | manual --db T --from DB --out M",
         "Test images and their ground-truth labels as PNG masks + JSON; agreement of two labellings", runLabels},
        {"db", "info DB [--json OUT] | check DB [--json OUT] | export DB --json OUT | import DB --json IN | merge DB SOURCE... | copy SOURCE DEST | migrate DB | rename DB --object NAME --to NEW | delete DB --object NAME",
         "The object database (an SQLite file, or a PostgreSQL server as postgresql://...): summary, integrity check, JSON "
         "export/import, merging databases, copying between the two kinds", runDb, false},
        {"calibrate", "--images LIST|FOLDER [--board 9x6] [--square 0.025] [--max-rms 2] --out calib.yml [--json OUT] [--ros DIR]",
         "Stereo calibration from chessboard pairs: corners, intrinsics, extrinsics, rectification", runCalibrate, false},
        {"calibrate-hand-eye", "(--arm SPEC --source CAMERA --calib STEREO.yml | --recording DIR) [--board 9x6] [--square 0.025] [--poses 15] [--centre x,y,z] [--rotate-about xyz|none] [--turn DEG] [--spread M] [--speed V] [--settle-s S] [--camera-fps F] [--max-residual-mm MM] [--max-residual-deg DEG] [--record DIR] --out hand_eye.yml [--json OUT]",
         "Hand-eye calibration: the camera's pose in the arm's base frame from a board the gripper holds, moved through planned poses "
         "(OpenCV's methods compared, the best kept); residuals per pose; refused over the limits",
         runCalibrateHandEye},
        {"extract", "--cloud FILE.pcd [--method euclidean|lccp] --json OUT [--labels-out FILE.pcd]",
         "Table-top objects from a point cloud: voxel grid, RANSAC plane, Euclidean clustering (or LCCP)", HEFT_IN_FULL(runExtract)},
        {"extract-eval", "--cloud FILE.pcd [--method euclidean|lccp] --json OUT",
         "The extraction scored against the cloud's per-point labels (mOSD): recall50, precision50, IoU", HEFT_IN_FULL(runExtractEval)},
        {"arm", "--arm jsonl:HOST:PORT|ur:HOST [--state] [--square SIDE [--centre x,y,z] | --waypoints \"x,y,z;...\"] [--speed V] [--timeout S]",
         "Drive a real arm through its driver: limits checked before sending, watchdog, Ctrl-C stops it", runArm},
        {"arm-server", "[--port 7070] [--bind 127.0.0.1]",
         "Serve the simulated arm over Heft's JSON-lines arm protocol (loopback only unless --bind says otherwise)",
         runArmServer},
        {"sim-serve", "[--arm-port N] [--camera-port N] [--bind 127.0.0.1] [--latency-ms MS] [--jitter-ms MS] [--drop F] [--clock-offset-s S] [--stall-after-s S] [--arm-drop-after-s S] [--calib-out FILE] [--truth-log CSV] [--jpeg-quality Q] [--set sim.NAME=V ...]",
         "Serve the simulated rig as network devices: its arm over heft-arm/1 and its stereo camera as MJPEG over HTTP, "
         "with injected latency, jitter, dropped frames and clock offset; prints the arm: and camera: specs",
         runSimServe},
        {"rgbd-teach", "--db DB --name NAME (--sim-object K | --cloud F.pcd --image I --rgbd-calib C | --tum-rgb R --tum-depth D [--intrinsics FILE]) [--cluster K] [--json OUT]",
         "Learn an object from one RGB-D capture (paper 2): table-top extraction, the cluster's mask in the camera, Gray-SIFT + CyColor",
         HEFT_IN_FULL(runRgbdTeach)},
        {"rgbd-recognize", "--db DB (--sim-scene S [--count N] | --cloud F.pcd --image I --rgbd-calib C | --tum-rgb R --tum-depth D [--intrinsics FILE]) [--feature fused|gray|cycolor] --json OUT",
         "Name every table-top object of an RGB-D capture (Bag of Words, histogram intersection) with its 3D position",
         HEFT_IN_FULL(runRgbdRecognize)},
        {"params", "[--json OUT]", "Every parameter with its value, default, unit, allowed values and description", runParams},
        {"paths", "[--json OUT]", "Where Heft finds its resources and keeps databases, recordings and settings", HEFT_IN_FULL(runPaths), false},
    };
    return table;
}

}  // namespace heft::app
