// SPDX-License-Identifier: MIT
#pragma once
// Documents shared by the document tests (test_validate, test_document_json, test_editor):
// a small valid one to break rule by rule, and a rich one with every member kind.
#include <cmath>
#include <string>

#include "volsig/tf.hpp"

namespace volsig::tf::test {

inline SpaceAxis axis(Quantity q, double min, double max, int bins) {
  return {.quantity = q, .min = min, .max = max, .bins = bins};
}

inline Widget widget(WidgetShape shape, double cx, double cy, double hx, double hy, Rgba c,
                     double softness = 0.5) {
  Widget w;
  w.shape = shape;
  w.centre = {cx, cy, 0};
  w.half = {hx, hy, 1};
  w.colour = c;
  w.softness = softness;
  return w;
}

// Spaces "value" (1D) and "vg" (value-gradmag); a curve "ramp", widgets "w" and an
// ensemble "e" over vg with three members (ramp extruded, w, ramp again); output "e".
inline Document small_document() {
  Document d;
  d.spaces = {
      {.id = "value", .axes = {axis(Quantity::value, 0, 1, 16)}},
      {.id = "vg", .axes = {axis(Quantity::value, 0, 1, 16), axis(Quantity::gradmag, 0, 2, 8)}}};
  Curve1D ramp{.colour = {{.x = 0, .r = 0, .g = 0, .b = 0}, {.x = 1, .r = 1, .g = 1, .b = 1}},
               .opacity = {{.x = 0, .a = 0}, {.x = 0.5f, .a = 0.25f}, {.x = 1, .a = 1}}};
  WidgetSet w{.widgets = {widget(WidgetShape::triangle, 0.5, 0, 0.1, 2, {1, 0.5f, 0, 0.8f}),
                          widget(WidgetShape::rectangle, 0.25, 1, 0.05, 0.5, {0, 0, 1, 0.5f}, 0)}};
  d.tfs = {{.id = "ramp", .space = "value", .name = "", .body = ramp},
           {.id = "w", .space = "vg", .name = "", .body = w}};
  d.ensembles = {{.id = "e",
                  .space = "vg",
                  .name = "",
                  .members = {{.ref = "ramp", .weight = 1, .op = Operator::add},
                              {.ref = "w", .weight = 0.5, .op = Operator::and_},
                              {.ref = "ramp", .weight = 0.25, .op = Operator::max}}}};
  d.output = "e";
  return d;
}

// Every member kind: 1D/2D/3D spaces, curves with a step, all widget shapes in 2D and 3D,
// a sampled TF, ensembles with every operator, extrusion, reduction and nesting, a
// timeline with every curve kind and key range maps, a document range map. Awkward
// numbers (1/3, 0.1, 1e-300, floats that are not short decimals) test exact round trips.
inline Document rich_document() {
  Document d;
  d.name = "rich — ∆ document";
  d.spaces = {
      {.id = "value", .axes = {axis(Quantity::value, -1.0 / 3, 1e5 + 0.1, 64)}},
      {.id = "vg", .axes = {axis(Quantity::value, 0, 1, 32), axis(Quantity::gradmag, 0, 2.5, 16)}},
      {.id = "vd", .axes = {axis(Quantity::value, 0, 1, 4), axis(Quantity::d2, -1, 1, 3)}},
      {.id = "vc", .axes = {axis(Quantity::value, 0, 1, 4), axis(Quantity::cov, 0, 3, 2)}},
      {.id = "vgd",
       .axes = {axis(Quantity::value, 0, 1, 8), axis(Quantity::gradmag, 0, 2.5, 8),
                axis(Quantity::d2, -1, 1, 4)}}};
  Curve1D ramp{.colour = {{.x = -1.0 / 3, .r = 0.1f, .g = 0.2f, .b = 0.3f},
                          {.x = 0.5, .r = 1.0f / 3, .g = 0, .b = 1},
                          {.x = 0.5, .r = 0.7f, .g = std::nextafter(1.0f, 0.0f), .b = 1e-30f},
                          {.x = 1e5, .r = 1, .g = 1, .b = 1}},
               .opacity = {{.x = 1e-300, .a = 0}, {.x = 0.1, .a = 0.1f}, {.x = 0.1, .a = 0.9f}}};
  WidgetSet w2{
      .widgets = {widget(WidgetShape::triangle, 0.5, 0, 0.1, 2, {1, 0.5f, 0, 0.8f}),
                  widget(WidgetShape::rectangle, 0.2, 1.0 / 7, 0.05, 0.3, {0, 0, 1, 0.5f}, 0),
                  widget(WidgetShape::ellipse, 0.7, 1.25, 0.2, 0.4, {0.3f, 0.6f, 0.9f, 1}, 1),
                  widget(WidgetShape::gaussian, 0.9, 2, 0.01, 0.2, {1, 1, 0, 0.123456789f})}};
  WidgetSet w3;
  for (WidgetShape s : {WidgetShape::triangle, WidgetShape::ellipse}) {
    Widget w = widget(s, 0.4, 0.5, 0.2, 1.5, {0.25f, 0.5f, 0.75f, 0.6f}, 0.3);
    w.centre[2] = -0.25;
    w.half[2] = 0.5;
    w3.widgets.push_back(w);
  }
  SampledTF sampled;
  for (int i = 0; i < 4 * 3; ++i)
    sampled.values.push_back({i / 11.0f, 1 - i / 11.0f, 0.5f, static_cast<float>(i % 3) / 2});
  d.tfs = {{.id = "ramp", .space = "value", .name = "the ramp", .body = ramp},
           {.id = "empty", .space = "value", .name = "", .body = Curve1D{}},
           {.id = "w2", .space = "vg", .name = "boundaries", .body = w2},
           {.id = "w3", .space = "vgd", .name = "", .body = w3},
           {.id = "s", .space = "vd", .name = "sampled", .body = sampled},
           {.id = "none", .space = "vc", .name = "", .body = WidgetSet{}}};
  d.ensembles = {{.id = "e",
                  .space = "vg",
                  .name = "mix",
                  .members = {{.ref = "ramp", .weight = 1, .op = Operator::add},
                              {.ref = "w2", .weight = 0.5, .op = Operator::and_},
                              {.ref = "w3", .weight = 1.0 / 3, .op = Operator::xor_},
                              {.ref = "ramp", .weight = 0, .op = Operator::subtract},
                              {.ref = "w2", .weight = 2, .op = Operator::max},
                              {.ref = "ramp", .weight = 1e-9, .op = Operator::multiply}}},
                 {.id = "f",
                  .space = "value",
                  .name = "",
                  .members = {{.ref = "e", .weight = 0.75, .op = Operator::and_},
                              {.ref = "s", .weight = 1, .op = Operator::add}}}};
  const RangeMap piecewise{.kind = RangeMap::Kind::piecewise,
                           .points = {{0, 0}, {0.25, 0.6}, {1, 1}}};
  const RangeMap equalize{.kind = RangeMap::Kind::equalize, .points = {{0, 0}, {0.5, 0.9}, {1, 1}}};
  d.timeline = Timeline{.space = "value",
                        .keys = {{.time = -2, .ref = "ramp", .range_map = std::nullopt},
                                 {.time = 0.1, .ref = "f", .range_map = piecewise},
                                 {.time = 1, .ref = "e", .range_map = equalize},
                                 {.time = 2.5, .ref = "ramp", .range_map = RangeMap{}},
                                 {.time = 1e6, .ref = "s", .range_map = std::nullopt}},
                        .curves = {{.kind = TransitionCurve::Kind::linear, .points = {}},
                                   {.kind = TransitionCurve::Kind::ease_in_out, .points = {}},
                                   {.kind = TransitionCurve::Kind::hold, .points = {}},
                                   {.kind = TransitionCurve::Kind::monotone,
                                    .points = {{0, 0}, {0.3, 0.7}, {1, 1}}}}};
  d.range_map = piecewise;
  d.output = "timeline";
  return d;
}

}  // namespace volsig::tf::test
