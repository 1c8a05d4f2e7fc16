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

int ReportCommands::report() const {
  report::writeReportHtml(run_folder_);
  const fs::path page = fs::path(run_folder_) / "report.html";
  std::cout << "written " << page.string() << " (" << fs::file_size(page) << " bytes)\n";
  return kExitOk;
}

int ReportCommands::compare() const {
  std::vector<report::RunHeadlines> runs;
  for (const auto& folder : compared_) runs.push_back(report::readHeadlines(folder));
  printSideBySide(runs);
  const fs::path out(compare_out_);
  if (fs::is_directory(out))
    throw Error("--out " + out.string() + " is a folder; give the page's file name, e.g. --out " +
                (out / "compare.html").string());
  const fs::path page_folder = out.has_parent_path() ? out.parent_path() : fs::path(".");
  const std::string page = report::compareReportHtml(compared_, page_folder.string());
  std::ofstream file(out, std::ios::binary);
  if (!file || !(file << page)) throw Error("cannot write '" + out.string() + "' (--out); check that its folder exists and is writable");
  std::cout << "comparison page: " << out.string() << "\n";
  return kExitOk;
}

}  // namespace aom::app
