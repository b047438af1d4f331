#include "gpkg_styles.hpp"

#include <fmt/format.h>
#include <gdal_priv.h>
#include <ogrsf_frmts.h>

#include <map>
#include <memory>

#include "vantage/core/error.hpp"

namespace vantage::report {

namespace {

// One QGIS symbol: `type` marker, line or fill; `props` its symbol layer's properties. QGIS
// 3.x reads the <prop k v> form of every release.
std::string symbol(const char* name, const char* type, const char* layer_class, const std::map<std::string, std::string>& props) {
  std::string p;
  for (const auto& [k, v] : props) p += fmt::format(R"(<prop k="{}" v="{}"/>)", k, v);
  return fmt::format(R"(<symbol type="{}" name="{}" alpha="1" clip_to_extent="1" force_rhr="0">)"
                     R"(<layer class="{}" enabled="1" pass="0" locked="0">{}</layer></symbol>)",
                     type, name, layer_class, p);
}

std::string single(const std::string& sym) {
  return R"(<renderer-v2 type="singleSymbol" symbollevels="0" enableorderby="0" forceraster="0"><symbols>)" + sym +
         "</symbols></renderer-v2>";
}

// Labels from one field, beside points or along lines.
std::string labels(const char* field, int placement) {
  return fmt::format(R"(<labeling type="simple"><settings calloutType="simple">)"
                     R"(<text-style fieldName="{}" fontSize="8" fontSizeUnit="Point" textColor="20,20,20,255" isExpression="0">)"
                     R"(<text-buffer bufferDraw="1" bufferSize="0.8" bufferColor="255,255,255,255"/></text-style>)"
                     R"(<placement placement="{}" dist="1.2"/><rendering drawLabels="1" obstacle="1"/></settings></labeling>)",
                     field, placement);
}

std::string document(const std::string& body) {
  return "<!DOCTYPE qgis PUBLIC 'http://mrcc.com/qgis.dtd' 'SYSTEM'>"
         R"(<qgis version="3.22.16" styleCategories="Symbology|Labeling">)" +
         body + "</qgis>";
}

std::string line(const char* name, const char* rgba, const char* width_mm) {
  return symbol(name, "line", "SimpleLine",
                {{"line_color", rgba}, {"line_width", width_mm}, {"line_width_unit", "MM"}, {"capstyle", "round"}});
}

}  // namespace

std::string layer_style_qml(const std::string& layer) {
  if (layer == "waypoints")
    return document(single(symbol("0", "marker", "SimpleMarker",
                                  {{"name", "circle"},
                                   {"color", "30,110,220,255"},
                                   {"outline_color", "255,255,255,255"},
                                   {"outline_width", "0.4"},
                                   {"size", "3"}})) +
                    labels("index", 0));
  if (layer == "legs")
    // Safe legs green, unsafe ones (through geometry or closer than --clearance) red and thicker.
    // Rules, not categories: OGR gives QGIS the boolean field as true/false, not 0/1.
    return document(R"(<renderer-v2 type="RuleRenderer" symbollevels="0" enableorderby="0" forceraster="0">)"
                    R"(<rules key="root"><rule key="safe" filter="NOT &quot;unsafe&quot;" label="safe" symbol="0"/>)"
                    R"(<rule key="unsafe" filter="&quot;unsafe&quot;" label="unsafe" symbol="1"/></rules><symbols>)" +
                    line("0", "40,150,60,255", "0.6") + line("1", "220,30,30,255", "1.2") + "</symbols></renderer-v2>");
  if (layer == "sight_legs")
    // As the maps draw them: in sight cyan, a leg that loses the pilot thick orange-red.
    return document(R"(<renderer-v2 type="RuleRenderer" symbollevels="0" enableorderby="0" forceraster="0">)"
                    R"(<rules key="root"><rule key="clear" filter="NOT &quot;lost&quot;" label="in sight" symbol="0"/>)"
                    R"(<rule key="lost" filter="&quot;lost&quot;" label="line of sight lost" symbol="1"/></rules><symbols>)" +
                    line("0", "0,230,255,255", "0.6") + line("1", "255,70,0,255", "1.2") + "</symbols></renderer-v2>");
  if (layer == "observers")
    return document(single(symbol("0", "marker", "SimpleMarker",
                                  {{"name", "diamond"},
                                   {"color", "35,35,35,255"},
                                   {"outline_color", "255,255,255,255"},
                                   {"outline_width", "0.4"},
                                   {"size", "3.4"}})) +
                    labels("label", 0));
  if (layer == "holes")
    return document(single(
        symbol("0", "fill", "SimpleFill",
               {{"color", "230,40,40,140"}, {"style", "solid"}, {"outline_color", "130,0,0,255"}, {"outline_width", "0.3"}})));
  if (layer == "footprints")
    return document(single(
        symbol("0", "fill", "SimpleFill",
               {{"color", "255,150,0,0"}, {"style", "no"}, {"outline_color", "255,150,0,200"}, {"outline_width", "0.26"}})));
  if (layer == "path") return document(single(line("0", "130,40,180,255", "0.8")));
  if (layer == "photos")
    return document(single(symbol("0", "marker", "SimpleMarker",
                                  {{"name", "triangle"},
                                   {"color", "0,160,120,255"},
                                   {"outline_color", "255,255,255,255"},
                                   {"outline_width", "0.3"},
                                   {"size", "2.6"}})));
  return "";
}

void write_layer_styles(GDALDataset& ds, const std::string& path, const std::vector<std::string>& layers) {
  char** opts = CSLSetNameValue(nullptr, "FID", "id");
  OGRLayer* t = ds.CreateLayer("layer_styles", nullptr, wkbNone, opts);
  CSLDestroy(opts);
  if (!t) throw_io_error(path, "cannot create the layer_styles table: " + std::string(CPLGetLastErrorMsg()));
  struct Column {
    const char* name;
    OGRFieldType type;
    OGRFieldSubType subtype;
  };
  const Column columns[] = {{"f_table_catalog", OFTString, OFSTNone},
                            {"f_table_schema", OFTString, OFSTNone},
                            {"f_table_name", OFTString, OFSTNone},
                            {"f_geometry_column", OFTString, OFSTNone},
                            {"styleName", OFTString, OFSTNone},
                            {"styleQML", OFTString, OFSTNone},
                            {"styleSLD", OFTString, OFSTNone},
                            {"useAsDefault", OFTInteger, OFSTBoolean},
                            {"description", OFTString, OFSTNone},
                            {"owner", OFTString, OFSTNone},
                            {"ui", OFTString, OFSTNone},
                            {"update_time", OFTDateTime, OFSTNone}};
  for (const auto& c : columns) {
    OGRFieldDefn d(c.name, c.type);
    d.SetSubType(c.subtype);
    if (t->CreateField(&d) != OGRERR_NONE) throw_io_error(path, std::string("cannot create layer_styles.") + c.name);
  }
  for (const auto& name : layers) {
    OGRFeature f(t->GetLayerDefn());
    f.SetField("f_table_catalog", "");
    f.SetField("f_table_schema", "");
    f.SetField("f_table_name", name.c_str());
    f.SetField("f_geometry_column", "geom");
    f.SetField("styleName", name.c_str());
    f.SetField("styleQML", layer_style_qml(name).c_str());
    f.SetField("styleSLD", "");
    f.SetField("useAsDefault", 1);
    f.SetField("description", "vantage default style");
    f.SetField("owner", "");
    f.SetField("ui", "");
    // A fixed time keeps the file a function of the run's inputs.
    f.SetField("update_time", 2000, 1, 1, 0, 0, 0.0f, 100);
    if (t->CreateFeature(&f) != OGRERR_NONE) throw_io_error(path, "cannot write the style of layer " + name);
  }
}

}  // namespace vantage::report
