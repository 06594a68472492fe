#pragma once
// A small, strict XML well-formedness checker for the report tests: the SVG and
// HTML that tubewatch writes are meant to be well-formed XML (the HTML is written
// in the polyglot style: void elements self-closed), so this parses them into a
// tree or says where they are broken. It accepts the XML declaration, a DOCTYPE,
// comments, elements with quoted attributes, text (a <script>'s is raw, as in HTML)
// and the five predefined entity
// references plus numeric ones; it rejects a raw '<' or '&' in text or in an
// attribute, duplicate attributes, unbalanced or crossed tags, and more than one root.
#include <cstddef>
#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace tubewatch::test {

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attrs;  ///< values with references decoded
  std::vector<std::unique_ptr<XmlElement>> children;
  std::string text;  ///< all character data directly inside, decoded

  /// Every descendant (and this) for which `pred` holds, in document order.
  void collect(const std::function<bool(const XmlElement&)>& pred,
               std::vector<const XmlElement*>& out) const {
    if (pred(*this)) out.push_back(this);
    for (const auto& c : children) c->collect(pred, out);
  }
  std::vector<const XmlElement*> find(const std::string& tag) const {
    std::vector<const XmlElement*> out;
    collect([&](const XmlElement& e) { return e.name == tag; }, out);
    return out;
  }
  /// Elements `tag` whose class attribute contains the word `cls`.
  std::vector<const XmlElement*> find_class(const std::string& tag, const std::string& cls) const {
    std::vector<const XmlElement*> out;
    collect(
        [&](const XmlElement& e) {
          if (e.name != tag) return false;
          auto it = e.attrs.find("class");
          if (it == e.attrs.end()) return false;
          const std::string padded = " " + it->second + " ";
          return padded.find(" " + cls + " ") != std::string::npos;
        },
        out);
    return out;
  }
  /// Text of this element and all descendants, concatenated.
  std::string all_text() const {
    std::string s = text;
    for (const auto& c : children) s += c->all_text();
    return s;
  }
};

class XmlParser {
 public:
  /// Parses a whole document; throws std::runtime_error("offset N: why") if it is
  /// not well formed.
  static std::unique_ptr<XmlElement> parse(std::string_view doc) {
    XmlParser p(doc);
    return p.document();
  }

 private:
  explicit XmlParser(std::string_view d) : d_(d) {}

  [[noreturn]] void fail(const std::string& why) const {
    throw std::runtime_error("offset " + std::to_string(i_) + ": " + why);
  }
  bool starts(std::string_view s) const { return d_.substr(i_, s.size()) == s; }
  void skip_ws() {
    while (i_ < d_.size() && (d_[i_] == ' ' || d_[i_] == '\n' || d_[i_] == '\t' || d_[i_] == '\r')) ++i_;
  }
  void skip_past(std::string_view end) {
    const auto k = d_.find(end, i_);
    if (k == std::string_view::npos) fail("unterminated construct, expected " + std::string(end));
    i_ = k + end.size();
  }
  static bool name_char(char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
           c == '_' || c == ':' || c == '.';
  }
  std::string name() {
    const std::size_t b = i_;
    while (i_ < d_.size() && name_char(d_[i_])) ++i_;
    if (b == i_) fail("expected a name");
    return std::string(d_.substr(b, i_ - b));
  }
  void misc() {  // comments, processing instructions, DOCTYPE, white space
    for (;;) {
      skip_ws();
      if (starts("<!--")) {
        skip_past("-->");
      } else if (starts("<?")) {
        skip_past("?>");
      } else if (starts("<!DOCTYPE") || starts("<!doctype")) {
        skip_past(">");
      } else {
        return;
      }
    }
  }
  std::string decode(std::string_view raw) {
    std::string out;
    for (std::size_t k = 0; k < raw.size(); ++k) {
      const char c = raw[k];
      if (c == '<') fail("raw '<' in text or attribute");
      if (c != '&') {
        out += c;
        continue;
      }
      const auto semi = raw.find(';', k);
      if (semi == std::string_view::npos) fail("'&' without ';'");
      const std::string_view ref = raw.substr(k + 1, semi - k - 1);
      if (ref == "amp") out += '&';
      else if (ref == "lt") out += '<';
      else if (ref == "gt") out += '>';
      else if (ref == "quot") out += '"';
      else if (ref == "apos") out += '\'';
      else if (ref.size() > 1 && ref[0] == '#') {
        const unsigned long cp = ref[1] == 'x' ? std::stoul(std::string(ref.substr(2)), nullptr, 16)
                                               : std::stoul(std::string(ref.substr(1)));
        if (cp < 0x80) out += static_cast<char>(cp);
        else out += '?';  // non-ASCII code points do not matter to the tests
      } else {
        fail("unknown entity &" + std::string(ref) + ";");
      }
      k = semi;
    }
    return out;
  }
  std::unique_ptr<XmlElement> element() {
    if (!starts("<")) fail("expected '<'");
    ++i_;
    auto e = std::make_unique<XmlElement>();
    e->name = name();
    for (;;) {
      const std::size_t before = i_;
      skip_ws();
      if (starts("/>")) {
        i_ += 2;
        return e;
      }
      if (starts(">")) {
        ++i_;
        break;
      }
      if (i_ == before) fail("expected white space before an attribute");
      const std::string an = name();
      skip_ws();
      if (!starts("=")) fail("attribute " + an + " without '='");
      ++i_;
      skip_ws();
      if (i_ >= d_.size() || (d_[i_] != '"' && d_[i_] != '\'')) fail("unquoted attribute " + an);
      const char q = d_[i_++];
      const auto end = d_.find(q, i_);
      if (end == std::string_view::npos) fail("unterminated attribute " + an);
      if (e->attrs.count(an) != 0) fail("duplicate attribute " + an);
      e->attrs[an] = decode(d_.substr(i_, end - i_));
      i_ = end + 1;
    }
    if (e->name == "script") {
      // HTML's raw text element: everything up to "</script" is its text, verbatim
      // (the report's inline three.js and viewer hold '<' and '&').
      const auto end = d_.find("</script", i_);
      if (end == std::string_view::npos) fail("unclosed <script>");
      e->text = std::string(d_.substr(i_, end - i_));
      i_ = end;
    }
    for (;;) {
      if (i_ >= d_.size()) fail("unclosed element <" + e->name + ">");
      if (starts("</")) {
        i_ += 2;
        const std::string n = name();
        if (n != e->name) fail("</" + n + "> closes <" + e->name + ">");
        skip_ws();
        if (!starts(">")) fail("expected '>'");
        ++i_;
        return e;
      }
      if (starts("<!--")) {
        skip_past("-->");
      } else if (starts("<")) {
        e->children.push_back(element());
      } else {
        const auto next = d_.find('<', i_);
        if (next == std::string_view::npos) fail("text runs to the end");
        e->text += decode(d_.substr(i_, next - i_));
        i_ = next;
      }
    }
  }
  std::unique_ptr<XmlElement> document() {
    misc();
    auto root = element();
    misc();
    if (i_ != d_.size()) fail("content after the root element");
    return root;
  }

  std::string_view d_;
  std::size_t i_ = 0;
};

}  // namespace tubewatch::test
