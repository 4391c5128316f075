#include "app/chessboard_args.h"

#include "core/error.h"

#include <cstdio>

namespace heft::app {

ChessboardSpec chessboardFromArgs(const Args& args) {
    ChessboardSpec board;
    std::string b = args.get("board", "9x6");
    char end = 0;
    if (std::sscanf(b.c_str(), "%dx%d%c", &board.innerCorners.width, &board.innerCorners.height, &end) != 2 ||
        board.innerCorners.width < 2 || board.innerCorners.height < 2)
        throw Error("--board: '" + b + "' is not COLSxROWS of inner corners, e.g. 9x6");
    board.square_m = args.getDouble("square", 0.025, 1e-4, 10, "m");
    return board;
}

}  // namespace heft::app
