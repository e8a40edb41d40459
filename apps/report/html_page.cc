#include "html_page.h"

namespace eocal::apps {

std::string Escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

HtmlPage::HtmlPage(std::string title) : title_(std::move(title)) {}

void HtmlPage::Heading(const std::string& text) { body_ += "<h2>" + Escape(text) + "</h2>\n"; }

void HtmlPage::Paragraph(const std::string& html) { body_ += "<p>" + html + "</p>\n"; }

void HtmlPage::Raw(const std::string& html) { body_ += html; }

void HtmlPage::Warnings(const std::vector<std::string>& warnings) {
  if (warnings.empty()) {
    body_ += "<div class=\"ok\">No warnings: every angle is determined and the fit is as the noise model predicts.</div>\n";
    return;
  }
  body_ += "<div class=\"warnings\"><strong>Warnings</strong><ul>\n";
  for (const std::string& w : warnings) body_ += "<li>" + Escape(w) + "</li>\n";
  body_ += "</ul></div>\n";
}

void HtmlPage::Table(const std::vector<std::vector<std::string>>& rows, const std::string& css_class) {
  body_ += "<table" + (css_class.empty() ? std::string() : " class=\"" + css_class + "\"") + ">\n";
  for (std::size_t r = 0; r < rows.size(); ++r) {
    body_ += "<tr>";
    for (const std::string& cell : rows[r]) {
      body_ += (r == 0 ? "<th>" : "<td>") + cell + (r == 0 ? "</th>" : "</td>");
    }
    body_ += "</tr>\n";
  }
  body_ += "</table>\n";
}

void HtmlPage::Chart(const std::string& svg, const std::string& caption) {
  ++charts_;
  body_ += "<figure class=\"chart\">" + svg + "<figcaption>" + Escape(caption) +
           "</figcaption></figure>\n";
}

std::string HtmlPage::Html() const {
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>" + Escape(title_) +
         "</title>\n<style>\n"
         "@page { size: A4; margin: 15mm; }\n"
         "body { font-family: sans-serif; font-size: 10pt; color: #222; max-width: 190mm; margin: 0 auto; }\n"
         "h1 { font-size: 16pt; } h2 { font-size: 12.5pt; border-bottom: 1px solid #999; margin-top: 1.4em; }\n"
         "table { border-collapse: collapse; margin: 0.5em 0; max-width: 100%; } td, th { border: 1px solid #bbb; padding: 2px 6px; text-align: right; }\n"
         "table.wrap { table-layout: fixed; width: 100%; } table.wrap td { overflow-wrap: anywhere; text-align: left; }\n"
         "th { background: #eee; } td:first-child, th:first-child { text-align: left; }\n"
         ".warnings { background: #fff3cd; border: 2px solid #d39e00; padding: 0.5em 1em; margin: 1em 0; }\n"
         ".ok { background: #e6f4ea; border: 1px solid #3c8c4c; padding: 0.5em 1em; margin: 1em 0; }\n"
         ".verdict { font-size: 1.1em; padding: 0.6em 1em; margin: 1em 0; overflow-wrap: anywhere; }\n"
         ".verdict.caution { background: #fff3cd; border: 2px solid #d39e00; }\n"
         ".verdict.bad { background: #f8d7da; border: 2px solid #b02a37; }\n"
         "figure.chart { margin: 0.8em 0; page-break-inside: avoid; break-inside: avoid; }\n"
         "figure.chart svg { width: 100%; height: auto; }\n"
         "figcaption { font-size: 9pt; color: #444; }\n"
         "code { font-size: 9pt; } .small { font-size: 8.5pt; word-break: break-all; }\n"
         "</style></head><body>\n<h1>" + Escape(title_) + "</h1>\n" + body_ +
         "<script>\n"
         "// Checks that every chart drew; the result is written to the page for readers and tests.\n"
         "window.addEventListener('error', e => { document.body.dataset.scriptErrors = (e.message || 'error'); });\n"
         "const charts = document.querySelectorAll('figure.chart');\n"
         "let drawn = 0;\n"
         "charts.forEach(f => { const s = f.querySelector('svg'); if (s && s.querySelectorAll('path, polyline, rect, image, circle').length > 3 && s.getBoundingClientRect().width > 100) drawn++; });\n"
         "document.body.dataset.charts = drawn + '/' + charts.length;\n"
         "// Legibility, as laid out at the page's width (which is also the printed width): labels of a\n"
         "// chart that run into each other, and the smallest label's height in CSS pixels. Each label is\n"
         "// its glyph box (without the line's leading: the middle 70 % of its height), turned as drawn;\n"
         "// two clash when the boxes overlap by more than a pixel on every axis that could separate them.\n"
         "const clashes = []; let smallest = 1e9;\n"
         "const quad = t => { const b = t.getBBox(), m = t.getScreenCTM(), y0 = b.y + 0.15 * b.height, y1 = b.y + 0.85 * b.height;\n"
         "  return [[b.x, y0], [b.x + b.width, y0], [b.x + b.width, y1], [b.x, y1]].map(([x, y]) => [m.a * x + m.c * y + m.e, m.b * x + m.d * y + m.f]); };\n"
         "const depth = (p, q) => { let least = 1e9;\n"
         "  for (const poly of [p, q]) for (let i = 0; i < 4; i++) {\n"
         "    const [x0, y0] = poly[i], [x1, y1] = poly[(i + 1) % 4], l = Math.hypot(x1 - x0, y1 - y0) || 1, n = [(y0 - y1) / l, (x1 - x0) / l];\n"
         "    const on = poly2 => poly2.map(([x, y]) => x * n[0] + y * n[1]);\n"
         "    const a = on(p), b = on(q);\n"
         "    least = Math.min(least, Math.min(Math.max(...a), Math.max(...b)) - Math.max(Math.min(...a), Math.min(...b)));\n"
         "  } return least; };\n"
         "charts.forEach((f, k) => {\n"
         "  const labels = [...f.querySelectorAll('svg text')].filter(t => t.textContent.trim() !== '' && t.getBBox().width > 0)\n"
         "    .map(t => [t.textContent.trim(), quad(t), t.getBoundingClientRect()]);\n"
         "  labels.forEach(([, , r]) => { smallest = Math.min(smallest, r.height); });\n"
         "  for (let i = 0; i < labels.length; i++) for (let j = i + 1; j < labels.length; j++) {\n"
         "    if (depth(labels[i][1], labels[j][1]) > 1) clashes.push('chart ' + (k + 1) + ': \\'' + labels[i][0] + '\\' / \\'' + labels[j][0] + '\\'');\n"
         "  }\n"
         "});\n"
         "document.body.dataset.labelClashes = clashes.length + (clashes.length ? ': ' + clashes.slice(0, 5).join('; ') : '');\n"
         "document.body.dataset.smallestLabelPx = smallest < 1e9 ? smallest.toFixed(1) : 'none';\n"
         "</script>\n</body></html>\n";
}

}  // namespace eocal::apps
