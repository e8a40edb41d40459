// A self-contained HTML page: styles inline, charts as inline SVG, printable
// on A4. The small script at its end only checks, for tests and for the
// reader, that every chart drew.
#pragma once

#include <string>
#include <vector>

namespace eocal::apps {

/// Text escaped for HTML.
std::string Escape(const std::string& text);

class HtmlPage {
 public:
  explicit HtmlPage(std::string title);

  void Heading(const std::string& text);       ///< a section
  void Paragraph(const std::string& html);     ///< raw HTML inside <p>
  void Warnings(const std::vector<std::string>& warnings);
  /// A table; cells are raw HTML; the first row is the header.
  void Table(const std::vector<std::vector<std::string>>& rows, const std::string& css_class = "");
  /// A chart: an SVG element and its caption.
  void Chart(const std::string& svg, const std::string& caption);
  void Raw(const std::string& html);

  /// The whole page.
  std::string Html() const;

 private:
  std::string title_;
  std::string body_;
  int charts_ = 0;
};

}  // namespace eocal::apps
