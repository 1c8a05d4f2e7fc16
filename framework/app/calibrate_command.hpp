#pragma once
// `aom calibrate CONFIG`: the camera's pose in the table frame from a ChArUco
// board lying on the table, or from landmark sheets of known size at known
// places (--sheets), written where the camera plugins read it.
#include <string>

#include "commands.hpp"

namespace aom::app {

struct CalibrateOptions {
  ConfigOptions config;
  std::string board;        ///< board file; empty = the built-in board (configs/boards/charuco_board.yaml)
  std::string sheets;       ///< landmark sheet layout file: calibrate from sheets instead of the board
  std::string out;          ///< camera file to write; empty = the camera's `pose_file` parameter
  int frames = 5;           ///< captures whose board corners are fitted together
  std::string board_image;  ///< write a printable image of the board here and stop
};

/// 0 written, 1 the board (or the sheets) was not found or the camera failed, 2 bad config or options.
int calibrateCommand(const CalibrateOptions& options);

}  // namespace aom::app
