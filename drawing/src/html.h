// The two HTML reports' shared pieces (plan_report.cc, tradeoff_report.cc): text escaped for HTML and
// the page's head, so that both pages are made the same way.
#pragma once

#include <string>

namespace pushgrasp {

// `text` with & < > " as entities: safe inside an element and a quoted attribute.
inline std::string Escape(const std::string& text) {
  std::string out;
  for (char c : text) {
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

// The page up to and with <body>: UTF-8, the title (escaped) and the style sheet `css` (CSS, as is).
inline std::string PageHead(const std::string& title, const std::string& css) {
  return "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>" + Escape(title) +
         "</title>\n<style>\n" + css + "</style>\n</head>\n<body>\n";
}

}  // namespace pushgrasp
