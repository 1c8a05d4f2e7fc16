#include "report_command.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <aom/errors.hpp>

#include "aom/report/report.hpp"
#include "commands.hpp"

namespace aom::app {
namespace fs = std::filesystem;

namespace {

/// Display width of UTF-8 text (each code point one column).
std::size_t columns(const std::string& text) {
  return std::size_t(std::count_if(text.begin(), text.end(), [](char c) { return (static_cast<unsigned char>(c) & 0xC0) != 0x80; }));
}

std::string padded(const std::string& text, std::size_t width) {
  return text + std::string(width > columns(text) ? width - columns(text) : 0, ' ');
}

/// Long values (a stop reason) cut so the table stays one line a figure.
std::string clipped(const std::string& text, std::size_t width) {
  if (columns(text) <= width) return text;
  return text.substr(0, width - 3) + "...";
}

void printSideBySide(const std::vector<report::RunHeadlines>& runs) {
  constexpr std::size_t kValueWidth = 34;
  std::size_t label_width = 6;
  for (const auto& row : runs.front().rows) label_width = std::max(label_width, columns(row.label));
  std::cout << padded("run", label_width);
  for (const auto& run : runs) std::cout << "  " << padded(clipped(run.name, kValueWidth), kValueWidth);
  std::cout << "\n";
  for (std::size_t r = 0; r < runs.front().rows.size(); ++r) {
    std::cout << padded(runs.front().rows[r].label, label_width);
    for (const auto& run : runs) std::cout << "  " << padded(clipped(run.rows[r].value, kValueWidth), kValueWidth);
    std::cout << "\n";
  }
}

}  // namespace

ReportCommands::ReportCommands(CLI::App& app) {
  report_ = app.add_subcommand("report", "write a run folder's report.html again from what the folder holds");
  report_->add_option("RUN_DIR", run_folder_, "the run folder (holds metrics.json)")->required();
  compare_ = app.add_subcommand(
      "compare", "print runs' headline figures side by side and write one page comparing them");
  compare_->add_option("RUN_DIR", compared_, "two or more run folders")->required()->expected(2, 64);
  compare_->add_option("--out", compare_out_, "the comparison page to write (default: compare.html here)");
}

int ReportCommands::run() const { return report_->parsed() ? report() : compare(); }

/// Reads each folder's headline figures; a folder that is not a finished run
/// is the command line's fault (exit 2), with the message saying why.
static bool readAll(const std::vector<std::string>& folders, const char* command, std::vector<report::RunHeadlines>& runs) {
  try {
    for (const auto& folder : folders) runs.push_back(report::readHeadlines(folder));
    return true;
  } catch (const Error& error) {
    std::cerr << "aom " << command << ": " << error.what() << "\n";
    return false;
  }
}

int ReportCommands::report() const {
  std::vector<report::RunHeadlines> run;
  if (!readAll({run_folder_}, "report", run)) return kExitInvalid;
  report::writeReportHtml(run_folder_);
  const fs::path page = fs::path(run_folder_) / "report.html";
  std::cout << "written " << page.string() << " (" << fs::file_size(page) << " bytes)\n";
  return kExitOk;
}

int ReportCommands::compare() const {
  const fs::path out(compare_out_);
  const fs::path page_folder = out.has_parent_path() ? out.parent_path() : fs::path(".");
  if (fs::is_directory(out) || !fs::is_directory(page_folder)) {
    std::cerr << "aom compare: --out " << out.string()
              << (fs::is_directory(out) ? " is a folder; give the page's file name, e.g. --out " + (out / "compare.html").string()
                                        : ": its folder " + page_folder.string() + " does not exist; create it or choose another")
              << "\n";
    return kExitInvalid;
  }
  std::vector<report::RunHeadlines> runs;
  if (!readAll(compared_, "compare", runs)) return kExitInvalid;
  printSideBySide(runs);
  const std::string page = report::compareReportHtml(compared_, page_folder.string());
  std::ofstream file(out, std::ios::binary);
  if (!file || !(file << page)) throw Error("cannot write '" + out.string() + "' (--out); check that its folder exists and is writable");
  std::cout << "comparison page: " << out.string() << "\n";
  return kExitOk;
}

}  // namespace aom::app
