#pragma once
// --board COLSxROWS and --square M, as `heft calibrate` and `heft calibrate-hand-eye` take them.
#include "app/cli_args.h"
#include "core/calib/stereo_calibrator.h"

namespace heft::app {

// Throws heft::Error naming the option when a value is malformed.
ChessboardSpec chessboardFromArgs(const Args& args);

}  // namespace heft::app
