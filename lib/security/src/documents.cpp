#include "documents.hpp"

#include <cstdio>
#include <vector>

#include "names.hpp"

namespace smcpc::security::detail {

namespace {

constexpr const char* kSchemaBase = "http://www.omg.org/spec/DDS-SECURITY/20170901/";

std::string dds_open(const char* xsd) {
  return std::string(
             "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
             "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
             "xsi:noNamespaceSchemaLocation=\"") +
         kSchemaBase + xsd + "\">\n";
}

// <publish> or <subscribe>: the topic, then its partitions only when there
// are some (without <partitions> a rule covers the default partition only).
void append_criteria(std::string& out, const char* element, const TopicGrant& grant) {
  out += "        <" + std::string(element) + ">\n";
  out += "          <topics><topic>" + xml_escape(grant.topic) + "</topic></topics>\n";
  if (!grant.partitions.empty()) {
    out += "          <partitions>";
    for (const std::string& p : grant.partitions) {
      out += "<partition>" + xml_escape(p) + "</partition>";
    }
    out += "</partitions>\n";
  }
  out += "        </" + std::string(element) + ">\n";
}

const TopicGrant* find_grant(const std::vector<TopicGrant>& grants, const std::string& topic) {
  for (const TopicGrant& g : grants) {
    if (g.topic == topic) return &g;
  }
  return nullptr;
}

std::string json_string(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char escaped[8];
          std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned>(c));
          out += escaped;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

}  // namespace

std::string xml_escape(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

std::string governance_xml(int domain_id) {
  // What follows <domains>, fixed: every topic protected and access-controlled.
  static constexpr const char* kRule =
      R"(      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
)";
  std::string out = dds_open("omg_shared_ca_governance.xsd");
  out += "  <domain_access_rules>\n    <domain_rule>\n";
  out += "      <domains><id>" + std::to_string(domain_id) + "</id></domains>\n";
  out += kRule;
  return out;
}

std::string permissions_xml(const Member& member, const Plan& plan, const Validity& validity) {
  const int domain_id = plan.domain_id;
  std::string out = dds_open("omg_shared_ca_permissions.xsd");
  out += "  <permissions>\n";
  out += "    <grant name=\"" + xml_escape(common_name_of(member.id, plan.subject_key)) + "\">\n";
  out += "      <subject_name>" + xml_escape(subject_of(member.id, plan.subject_key)) +
         "</subject_name>\n";
  out += "      <validity><not_before>" + utc_timestamp(validity.not_before) +
         "</not_before><not_after>" + utc_timestamp(validity.not_after) +
         "</not_after></validity>\n";

  // One allow_rule per topic, holding its publish and its subscribe. Fast
  // DDS decides an endpoint on the first rule naming its topic in that
  // direction, so a topic's partitions must all be in one rule; and this is
  // the one form both vendors were measured to read alike.
  std::vector<std::string> topics;
  for (const TopicGrant& g : member.publish) topics.push_back(g.topic);
  for (const TopicGrant& g : member.subscribe) {
    if (find_grant(member.publish, g.topic) == nullptr) topics.push_back(g.topic);
  }
  const std::string domains =
      "        <domains><id>" + std::to_string(domain_id) + "</id></domains>\n";
  for (const std::string& topic : topics) {
    out += "      <allow_rule>\n" + domains;
    if (const TopicGrant* g = find_grant(member.publish, topic)) {
      append_criteria(out, "publish", *g);
    }
    if (const TopicGrant* g = find_grant(member.subscribe, topic)) {
      append_criteria(out, "subscribe", *g);
    }
    out += "      </allow_rule>\n";
  }
  out += "      <default>DENY</default>\n";
  out += "    </grant>\n";
  out += "  </permissions>\n";
  out += "</dds>\n";
  return out;
}

std::string identities_json(const Plan& plan) {
  std::string out = "{\n  \"domain_id\": " + std::to_string(plan.domain_id) + ",\n";
  out += "  \"processes\": {";
  const char* separator = "\n";
  for (const Member& m : plan.members) {
    out += separator;
    out += "    " + json_string(m.id) + ": {\"slot\": " + json_string(slot_of(m.id)) +
           ", \"subject\": " + json_string(subject_of(m.id, plan.subject_key)) + "}";
    separator = ",\n";
  }
  out += plan.members.empty() ? "}\n}\n" : "\n  }\n}\n";
  return out;
}

}  // namespace smcpc::security::detail
