#include "html.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace aom::report {

std::string escaped(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string shown(double value, int digits) {
  if (std::isnan(value)) return "–";
  std::ostringstream out;
  out.precision(digits);
  out << value;
  return out.str();
}

std::string fixed(double value, int decimals) {
  if (std::isnan(value)) return "–";
  std::ostringstream out;
  out << std::fixed << std::setprecision(decimals) << value;
  return out.str();
}

std::string percent(double share) { return std::isnan(share) ? "–" : fixed(100.0 * share, 1) + " %"; }

const char* pageStyle() {
  return "body{font:14px/1.45 system-ui,sans-serif;margin:16px auto;max-width:1240px;padding:0 16px;color:#222}"
         "h1{font-size:20px;margin:4px 0 8px}h2{font-size:17px;margin-top:26px;border-bottom:1px solid #ddd}"
         "h3{font-size:14px;margin:14px 0 4px}a{color:#0060a8}small,.meta{color:#666}"
         ".scroll{overflow-x:auto;max-width:100%}"
         "table{border-collapse:collapse;font-size:12.5px}td,th{border:1px solid #ddd;padding:2px 6px;text-align:right;"
         "vertical-align:top;white-space:nowrap}th{background:#f4f4f4}td.l,th.l{text-align:left;white-space:normal}"
         "td details{max-width:520px;text-align:left}td summary{cursor:pointer}"
         ".top{display:flex;flex-wrap:wrap;gap:16px;align-items:flex-start}"
         ".card ul{margin:4px 0;padding-left:20px}.card h3{margin:10px 0 2px}"
         ".card{flex:1 1 460px;min-width:0;border:1px solid #ddd;border-radius:6px;padding:10px 14px;background:#fcfcfc}"
         ".verdict{font-size:17px;font-weight:600;margin:2px 0 6px}.ok{color:#1a7f37}.bad{color:#b00}.warn{color:#a40}"
         ".figures{display:grid;grid-template-columns:repeat(4,minmax(0,1fr));gap:4px 12px;margin:6px 0}"
         ".figures div b{display:block;font-size:18px}.figures div span{font-size:11.5px;color:#555}"
         ".viewer{flex:1 1 520px;min-width:0;border:1px solid #ddd;border-radius:6px;padding:6px}"
         "#aom-viewer{height:340px;width:100%;position:relative}#aom-viewer canvas{display:block}"
         ".swatch{white-space:nowrap}.swatch i{display:inline-block;width:10px;height:10px;margin:0 4px 0 0;border-radius:2px}"
         ".controls{font-size:12.5px;display:flex;flex-wrap:wrap;gap:4px 12px;align-items:center;margin-bottom:4px}"
         ".plots{display:flex;flex-wrap:wrap;gap:8px 24px}.plots svg{max-width:100%;height:auto}"
         ".pictures{display:flex;flex-wrap:wrap;gap:8px}figure{margin:0}figcaption{font-size:11px;color:#555}"
         "pre{background:#f6f6f6;padding:8px;overflow-x:auto;font-size:12px}";
}

std::string folded(const std::string& text, std::size_t keep) {
  if (text.size() <= keep) return escaped(text);
  std::size_t cut = text.rfind(' ', keep);
  if (cut == std::string::npos || cut < keep / 2) cut = keep;
  return "<details><summary>" + escaped(text.substr(0, cut)) + " …</summary>" + escaped(text) + "</details>";
}

std::string htmlTable(const std::vector<std::string>& header, const std::vector<std::vector<std::string>>& rows,
                      const std::string& css_class) {
  std::ostringstream html;
  html << "<div class=scroll><table" << (css_class.empty() ? "" : " class=" + css_class) << "><tr>";
  for (const auto& h : header) html << "<th>" << h << "</th>";
  html << "</tr>\n";
  for (const auto& row : rows) {
    html << "<tr>";
    for (const auto& cell : row) html << (cell.rfind("<td", 0) == 0 ? cell : "<td>" + cell + "</td>");
    html << "</tr>\n";
  }
  html << "</table></div>\n";
  return html.str();
}

std::string scrollingTable(const CsvTable& table, std::size_t fold_at) {
  std::vector<std::string> header;
  for (const auto& h : table.header) header.push_back(escaped(h));
  std::vector<std::vector<std::string>> rows;
  for (const auto& row : table.rows) {
    std::vector<std::string> cells;
    for (const auto& field : row)
      cells.push_back(field.size() > fold_at ? "<td class=l>" + folded(field) + "</td>" : escaped(field));
    rows.push_back(std::move(cells));
  }
  return htmlTable(header, rows);
}

}  // namespace aom::report
