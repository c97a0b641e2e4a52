#include "common/dds/config_merge.hpp"

#include <tinyxml2.h>

#include <set>
#include <vector>

namespace qs::dds {

namespace {

using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

// The <Domain> of a configuration document, or nullptr.
XMLElement* domain_of(XMLDocument& doc) {
  XMLElement* root = doc.RootElement();
  if (!root || std::string(root->Name()) != "CycloneDDS") return nullptr;
  return root->FirstChildElement("Domain");
}

// A list or a value: replaced whole, never merged child by child.
bool replaced_whole(const XMLElement& e) {
  if (!e.FirstChildElement()) return true;
  std::set<std::string> names;
  for (const XMLElement* c = e.FirstChildElement(); c; c = c->NextSiblingElement())
    if (c->FirstAttribute() || !names.insert(c->Name()).second) return true;
  return false;
}

struct Account {
  std::vector<std::string> replaced, added, kept;
};

std::string join(const std::string& path, const char* name) {
  return path.empty() ? std::string(name) : path + "/" + name;
}

// Merges the user's element `u` into the project's `p` (both sections).
void merge_into(XMLElement& p, const XMLElement& u, const std::string& path, Account& account) {
  std::set<std::string> given;
  for (const XMLElement* c = u.FirstChildElement(); c; c = c->NextSiblingElement()) {
    given.insert(c->Name());
    XMLElement* mine = p.FirstChildElement(c->Name());
    const std::string where = join(path, c->Name());
    if (mine && !replaced_whole(*c) && !replaced_whole(*mine)) {
      merge_into(*mine, *c, where, account);
      continue;
    }
    XMLElement* copy = c->DeepClone(p.GetDocument())->ToElement();
    if (mine) {
      p.InsertAfterChild(mine, copy);
      p.DeleteChild(mine);
      account.replaced.push_back(where);
    } else {
      p.InsertEndChild(copy);
      account.added.push_back(where);
    }
  }
  for (const XMLElement* c = p.FirstChildElement(); c; c = c->NextSiblingElement())
    if (!given.count(c->Name())) account.kept.push_back(join(path, c->Name()));
}

std::string listed(const char* what, const std::vector<std::string>& v) {
  if (v.empty()) return "";
  std::string s = what;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : " ") + v[i];
  return s;
}

std::string account_text(const Account& a) {
  std::string s;
  for (const std::string& part :
       {listed("replaced", a.replaced), listed("added", a.added), listed("kept", a.kept)})
    if (!part.empty()) s += (s.empty() ? "" : "; ") + part;
  return s.empty() ? "nothing to merge" : s;
}

}  // namespace

ConfigMerge merge_config_xml(const std::string& project_xml, const std::string& user_xml) {
  ConfigMerge out;
  XMLDocument project, user;
  if (project.Parse(project_xml.c_str()) != tinyxml2::XML_SUCCESS || !domain_of(project)) {
    out.error = "the project's configuration is invalid";
    return out;
  }
  if (user.Parse(user_xml.c_str()) != tinyxml2::XML_SUCCESS) {
    out.error = std::string("not valid XML (") + user.ErrorStr() + ")";
    return out;
  }
  XMLElement* u = domain_of(user);
  if (!u) {
    out.error = "not a Cyclone configuration: expected <CycloneDDS><Domain ...>";
    return out;
  }
  XMLElement* p = domain_of(project);
  for (const tinyxml2::XMLAttribute* a = u->FirstAttribute(); a; a = a->Next())
    p->SetAttribute(a->Name(), a->Value());
  Account account;
  merge_into(*p, *u, "", account);
  tinyxml2::XMLPrinter printer(nullptr, true);
  project.Print(&printer);
  out.xml = printer.CStr();
  out.account = account_text(account);
  return out;
}

}  // namespace qs::dds
