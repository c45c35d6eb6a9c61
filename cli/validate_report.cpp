// `ihi validate`, the written results: results.json (every number) and report.html (one
// self-contained file: tables, the inline SVG figures, a self-check for browsers).
#include <algorithm>
#include <cmath>
#include <ctime>

#include <fmt/format.h>

#include "validate_sections.hpp"

namespace ihi::cli::validate {

namespace {

std::string fmtg(double v, int sig = 4) { return std::isfinite(v) ? fmt::format("{:.{}g}", v, sig) : "—"; }

// A mean that is zero to within rounding against `scale` (Y of a straight run: 1e-15 N) as 0.
double zero_noise(double v, double scale) { return std::abs(v) <= 1e-9 * std::abs(scale) ? 0.0 : v; }

// The as-run run of a case and its conditions, or nulls.
std::pair<const job*, const as_run_conditions*> as_run(const case_index& ix, const std::vector<as_run_conditions>& cond,
                                                       const std::string& id) {
    for (const auto& c : cond)
        if (c.case_id == id) {
            for (const auto& j : ix.jobs())
                if (j.as_run_of == id) return {&j, &c};
        }
    return {nullptr, nullptr};
}

}  // namespace

json results_json(const validate_options& o, const case_index& ix, const comparisons& cmp, const bands& bd,
                  const std::vector<as_run_conditions>& cond, const std::vector<check_row>& check_rows, std::size_t n_measured) {
    int inside_band = 0;
    json cases = json::array();
    for (const auto& j : ix.jobs()) {
        if (!j.write_dir) continue;
        json p = json::object();
        for (const auto& [k, v] : j.sc.manoeuvre->parameters()) p[k] = v;
        auto stats = [](const ihi::force_stats& f) {
            return json{{"X_N", f.X.mean}, {"Y_N", f.Y.mean}, {"N_Nm", f.N.mean}};
        };
        json c{{"case_id", j.id},
               {"manoeuvre", j.sc.manoeuvre->type()},
               {"parameters", p},
               {"window_s", {j.r.steady_from, j.r.duration}},
               {"predicted",
                {{"total", stats(j.r.total)},
                 {"breaking", stats(j.r.breaking)},
                 {"clearing", stats(j.r.clearing)},
                 {"buoyancy", stats(j.r.buoyancy)},
                 {"channel_width_m", {{"mean", j.r.channel_width_mean}, {"min", j.r.channel_width_min}, {"max", j.r.channel_width_max}}}}},
               {"wall_time_per_step_s", j.r.wall_time_per_step}};
        if (j.sc.model.ice.condition != ihi::ice_condition::level)
            c["ice_condition"] = ihi::to_string(j.sc.model.ice.condition);
        if (j.sc.manoeuvre->type() == std::string("straight")) {
            const auto l = ihi::lindqvist_resistance(*ihi::make_model(j.sc.model), j.sc.manoeuvre->nominal_speed());
            c["lindqvist_resistance_N"] = l.total;
        }
        if (const auto b = bd.find(j.id); b != bd.end()) {
            auto q = [&](const std::string& key) {
                const quantity_band& v = b->second.q.at(key);
                return json{{"p5", v.p5}, {"p50", v.p50}, {"p95", v.p95}};
            };
            json u{{"samples", b->second.n}};
            for (const char* mod : {"total", "breaking", "clearing", "buoyancy"})
                u[mod] = {{"X_N", q(std::string(mod) + ".X")}, {"Y_N", q(std::string(mod) + ".Y")}, {"N_Nm", q(std::string(mod) + ".N")}};
            u["channel_width_m"] = q("channel_width");
            c["uncertainty"] = u;
        }
        const auto [ar, ac] = as_run(ix, cond, j.id);
        if (ar) {
            json v = json::object();
            for (const auto& [k, x] : ac->values) v[k] = x;
            c["as_run"] = {{"conditions", v},
                           {"source", ac->source},
                           {"predicted",
                            {{"total", stats(ar->r.total)},
                             {"breaking", stats(ar->r.breaking)},
                             {"clearing", stats(ar->r.clearing)},
                             {"buoyancy", stats(ar->r.buoyancy)},
                             {"channel_width_m", {{"mean", ar->r.channel_width_mean}, {"min", ar->r.channel_width_min}, {"max", ar->r.channel_width_max}}}}}};
        }
        json m = json::array();
        for (const auto& x : cmp.cmp)
            if (x.measured.case_id == j.id) {
                m.push_back({{"quantity", x.measured.quantity},
                             {"measured_si", x.measured.value},
                             {"uncertainty_si", x.measured.uncertainty},
                             {"unit_in_file", x.measured.unit},
                             {"source", x.measured.source},
                             {"predicted_si", x.predicted},
                             {"error_si", x.error},
                             {"relative_error", x.relative_error},
                             {"tolerance", x.measured.tolerance},
                             {"allowed_si", x.allowed},
                             {"inside_tolerance", x.inside}});
                if (ar) {
                    const ihi::comparison a = ihi::compare(x.measured, ihi::predicted_value(ar->r, x.measured.quantity));
                    m.back()["as_run_predicted_si"] = a.predicted;
                    m.back()["as_run_error_si"] = a.error;
                    m.back()["as_run_inside_tolerance"] = a.inside;
                }
                if (const quantity_band* b = band_of(bd, j.id, x.measured.quantity)) {
                    const band_verdict v = judge_band(*b, x.measured);
                    m.back()["band_p50_si"] = b->p50;
                    m.back()["band_si"] = {v.lo, v.hi};
                    m.back()["inside_band"] = v.inside;
                    inside_band += v.inside ? 1 : 0;
                }
            }
        c["measured"] = m;
        cases.push_back(c);
    }
    json jchecks = json::array();
    for (const auto& r : check_rows)
        jchecks.push_back({{"check", r.name}, {"quantity", r.quantity}, {"reference", r.reference}, {"value", r.value},
                           {"relative_deviation", r.deviation}, {"tolerance", r.tolerance}, {"ok", r.ok}});
    const int inside = cmp.inside();
    json out{{"software", {{"name", "ihi"}, {"version", ihi::library_version()}}},
                 {"matrix", o.matrix},
                 {"quick", o.quick},
                 {"measured_file", o.measured},
                 {"summary", {{"cases", cases.size()}, {"measured_values", n_measured}, {"compared", cmp.cmp.size()}, {"inside_tolerance", inside},
                              {"measured_for_cases_not_run", cmp.not_run.size()}}},
                 {"cases", cases},
                 {"numerical_checks", jchecks}};
    if (o.samples > 0) {
        // The input uncertainties sampled (validation/README.md, "Uncertainty bands").
        const uncertainty_def u = load_uncertainty(o.uncertainty);
        auto d = [](const input_distribution& x, const char* applies) {
            switch (x.type) {
                case input_distribution::kind::normal: return json{{"applies_as", applies}, {"distribution", "normal"}, {"mean", x.a}, {"sd", x.b}};
                case input_distribution::kind::uniform: return json{{"applies_as", applies}, {"distribution", "uniform"}, {"min", x.a}, {"max", x.b}};
                default: return json{{"applies_as", applies}, {"distribution", "none"}};
            }
        };
        out["summary"]["inside_band"] = inside_band;
        out["uncertainty"] = {{"samples", o.samples},
                              {"seed", o.seed},
                              {"file", o.uncertainty},
                              {"percentiles", "nearest rank: P_q = the value of rank ceil(q n) of the n sample means"},
                              {"band_rule", "inside when P5 - u <= measured <= P95 + u (u: the measured value's uncertainty)"},
                              {"inputs",
                               {{"thickness", d(u.thickness, "factor on the nominal")},
                                {"flexural_strength", d(u.flexural_strength, "value [Pa]")},
                                {"friction", d(u.friction, "factor on the nominal")},
                                {"drift_deg", d(u.drift_deg, "offset on the commanded drift [deg] (constant-radius cases)")}}}};
    }
    return out;
}

std::string report_html(const validate_options& o, const case_index& ix, const comparisons& cmp, const bands& bd,
                        const std::vector<as_run_conditions>& cond, const std::vector<check_row>& check_rows, const std::vector<figure>& figs, std::size_t n_cases,
                        double lam) {
    std::string h;
    h += "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>ihi validation report: Terry Fox matrix</title>\n<style>\n"
         "body{font-family:sans-serif;margin:24px;max-width:1320px;color:#222;background:#fff}table{border-collapse:collapse;margin:8px 0 18px}"
         "td,th{border:1px solid #bbb;padding:3px 7px;font-size:13px;text-align:right}th{background:#eee}td.l,th.l{text-align:left}"
         ".fig{display:inline-block;vertical-align:top;margin:8px;width:630px}.cap{font-size:12px;color:#444}.bad{color:#b00;font-weight:bold}"
         ".ok{color:#070}</style></head>\n<body>\n";
    std::time_t now = std::time(nullptr);
    char date[32];
    std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
    h += fmt::format("<h1>ihi validation report: the Terry Fox matrix</h1>\n<p>ihi {} · {} · matrix <code>{}</code> · {} cases{} · "
                     "measured data: {}</p>\n",
                     html_escape(ihi::library_version()), date, html_escape(o.matrix), n_cases, o.quick ? " (quick: shortened windows)" : "",
                     o.measured.empty() ? "<b>none supplied</b>" : "<code>" + html_escape(o.measured) + "</code>");
    h += "<h2>What this report compares ihi with</h2>\n<table><tr><th class=l>comparison</th><th class=l>status in this report</th></tr>\n";
    h += fmt::format("<tr><td class=l>Terry Fox PMM measurements (NRC-IOT model tests)</td><td class=l>{}</td></tr>\n",
                     cmp.cmp.empty() ? "<span class=bad>not compared</span>: the measurements are not public; supply them with "
                                   "<code>--measured FILE</code> (validation/README.md)"
                                 : fmt::format("{} values compared, {} inside their tolerance", cmp.cmp.size(), cmp.inside()));
    h += "<tr><td class=l>Lindqvist (1989) straight-ahead resistance, same hull angles and ice</td><td class=l>cross-check (an empirical "
         "formula, not data): figure 1</td></tr>\n";
    h += fmt::format("<tr><td class=l>numerical checks: dt, segment count, Froude scaling</td><td class=l>{}</td></tr>\n",
                     check_rows.empty() ? "not run" : "figure 7 below");
    h += "<tr><td class=l>physics invariants (zero ice, symmetry, determinism, reference implementation)</td><td class=l>the test suite "
         "(<code>tests/</code>), not this report</td></tr>\n</table>\n";
    h += "<p>The hull is the Terry Fox-<i>like</i> parametric hull (hulls/README.md: its shape values are assumed), so no number here "
         "is a prediction for the real ship until the real lines are used.</p>\n";
    if (!cmp.cmp.empty()) {
        const bool with_band = !bd.empty();
        h += "<h2>Measured vs predicted</h2>\n<table><tr><th class=l>case</th><th class=l>quantity</th><th>measured (SI)</th><th>"
             "uncertainty</th><th>predicted</th><th>error</th><th>error [%]</th><th>tolerance [%]</th><th class=l>verdict</th>";
        const bool with_as_run = !cond.empty();
        if (with_as_run) h += "<th>predicted at the as-run conditions</th><th class=l>as-run verdict</th>";
        if (with_band) h += "<th>P5 − u … P95 + u</th><th class=l>band verdict</th>";
        h += "<th class=l>source</th></tr>\n";
        for (const auto& c : cmp.cmp) {
            h += fmt::format("<tr><td class=l>{}</td><td class=l>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{:.1f}</td><td>{:.0f}</td>"
                             "<td class=l><span class={}>{}</span></td>",
                             html_escape(c.measured.case_id), html_escape(c.measured.quantity), fmtg(c.measured.value), fmtg(c.measured.uncertainty),
                             fmtg(c.predicted), fmtg(c.error), 100 * c.relative_error, 100 * c.measured.tolerance, c.inside ? "ok" : "bad",
                             c.inside ? "inside" : "outside");
            if (with_as_run) {
                if (const job* ar = as_run(ix, cond, c.measured.case_id).first) {
                    const ihi::comparison a = ihi::compare(c.measured, ihi::predicted_value(ar->r, c.measured.quantity));
                    h += fmt::format("<td>{}</td><td class=l><span class={}>{}</span></td>", fmtg(a.predicted), a.inside ? "ok" : "bad",
                                     a.inside ? "inside" : "outside");
                } else {
                    h += "<td>—</td><td class=l>— (nominal only)</td>";
                }
            }
            if (with_band) {
                if (const quantity_band* b = band_of(bd, c.measured.case_id, c.measured.quantity)) {
                    const band_verdict v = judge_band(*b, c.measured);
                    h += fmt::format("<td>{} … {}</td><td class=l><span class={}>{}</span></td>", fmtg(v.lo), fmtg(v.hi), v.inside ? "ok" : "bad",
                                     v.inside ? "inside" : "outside");
                } else {
                    h += "<td>—</td><td class=l>—</td>";
                }
            }
            h += fmt::format("<td class=l>{}</td></tr>\n", html_escape(c.measured.source));
        }
        h += "</table>\n";
        if (with_band)
            h += "<p class=cap>Band verdict: the measured value against the P5–P95 band of the samples widened by the value's own "
                 "uncertainty u on each side (P5 − u ≤ measured ≤ P95 + u); the tolerance verdict is today's rule.</p>\n";
    }
    if (!cond.empty()) {
        h += fmt::format("<h2>As-run conditions</h2>\n<p>From <code>{}</code>: each listed case run again at the ice, speed and drift "
                         "of its test (empty cells: the nominal value), labelled <b>as run</b>, beside the <b>nominal</b> prediction of "
                         "the matrix. The figures show the nominal predictions.</p>\n<table><tr><th class=l>case</th><th class=l>as-run "
                         "conditions (SI)</th><th>X nominal / as run [N]</th><th>Y nominal / as run [N]</th><th>N nominal / as run [N m]"
                         "</th><th class=l>source</th></tr>\n",
                         html_escape(o.conditions));
        for (const auto& c : cond) {
            const job* ar = as_run(ix, cond, c.case_id).first;
            if (!ar || !ix.has(c.case_id)) continue;
            const auto& r = ix.res(c.case_id);
            std::string vals;
            for (const auto& [k, v] : c.values) vals += (vals.empty() ? "" : ", ") + k + " = " + fmtg(v, 5);
            h += fmt::format("<tr><td class=l>{}</td><td class=l>{}</td><td>{} / {}</td><td>{} / {}</td><td>{} / {}</td><td class=l>{}</td></tr>\n",
                             html_escape(c.case_id), html_escape(vals), fmtg(r.total.X.mean), fmtg(ar->r.total.X.mean),
                             fmtg(zero_noise(r.total.Y.mean, r.total.X.mean)), fmtg(zero_noise(ar->r.total.Y.mean, ar->r.total.X.mean)),
                             fmtg(zero_noise(r.total.N.mean, r.total.X.mean * ar->sc.model.hull.length)),
                             fmtg(zero_noise(ar->r.total.N.mean, ar->r.total.X.mean * ar->sc.model.hull.length)), html_escape(c.source));
        }
        h += "</table>\n";
    }
    if (!bd.empty()) {
        const auto& first = bd.begin()->second;
        h += fmt::format(
            "<h2>Uncertainty bands</h2>\n<p>{} Monte-Carlo samples per case (seed {}{}): the inputs drawn from their "
            "uncertainties (validation/README.md, \"Uncertainty bands\"), each sample a whole run; P5 / P50 / P95 of "
            "the "
            "steady-window means (nearest rank{}). The figures draw the P5–P95 band (shaded) and P50 (dotted).</p>\n",
            first.n, o.seed,
            o.uncertainty.empty() ? ", default uncertainties"
                                  : ", uncertainties from <code>" + html_escape(o.uncertainty) + "</code>",
            first.n < 20 ? "; with fewer than 20 samples P5 and P95 are the smallest and the largest sample" : "");
        h += "<table><tr><th class=l>case</th><th>X nominal [N]</th><th>X P5 / P50 / P95 [N]</th><th>Y nominal [N]</th><th>Y P5 / P50 / P95 "
             "[N]</th><th>N nominal [N m]</th><th>N P5 / P50 / P95 [N m]</th></tr>\n";
        for (const auto& [id, b] : bd) {
            if (!ix.has(id)) continue;
            const auto& r = ix.res(id);
            auto trio = [&](const char* k) {
                const quantity_band& q = b.q.at(k);
                return fmtg(q.p5) + " / " + fmtg(q.p50) + " / " + fmtg(q.p95);
            };
            h += fmt::format("<tr><td class=l>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n", html_escape(id),
                             fmtg(r.total.X.mean), trio("total.X"), fmtg(r.total.Y.mean), trio("total.Y"), fmtg(r.total.N.mean), trio("total.N"));
        }
        h += "</table>\n";
    }
    if (!cmp.not_run.empty())
        h += fmt::format("<p>{} measured values belong to cases not selected with --cases and were not compared.</p>\n", cmp.not_run.size());
    h += "<h2>Figures</h2>\n<p id=\"figure-check\">figure check: not run (needs a browser with scripts)</p>\n";
    for (const auto& [c, cap] : figs)
        h += "<div class=fig>" + ihi::cli::render_svg(c) + "<div class=cap>" + html_escape(cap) + "</div></div>\n";
    h += "<h2 id=\"checks\">7. Numerical checks</h2>\n<div class=\"figure-table\" id=\"fig7\">\n";
    if (check_rows.empty()) {
        h += "<p>Not run (--no-checks, or straight_v030 / turn_r10_v030 missing from the matrix).</p>\n";
    } else {
        h += "<table><tr><th class=l>check</th><th class=l>quantity</th><th>reference</th><th>check run</th><th>deviation [%]</th><th>"
             "tolerance [%]</th><th class=l>verdict</th></tr>\n";
        for (const auto& r : check_rows)
            h += fmt::format(
                "<tr><td class=l>{}</td><td class=l>{}</td><td>{}</td><td>{}</td><td>{:.3f}</td><td>{:.0f}</td><td "
                "class=l><span "
                "class={}>{}</span></td></tr>\n",
                html_escape(r.name),
                html_escape(r.quantity) + (r.quantity == "N"               ? " [N m]"
                                           : r.quantity == "channel width" ? " [m]"
                                                                           : " [N]"),
                fmtg(r.reference, 6), fmtg(r.value, 6),
                std::abs(100 * r.deviation) < 5e-4 ? 0.0 : 100 * r.deviation,  // never "-0.000"
                100 * r.tolerance, r.ok ? "ok" : "bad", r.ok ? "ok" : "outside");
        h += "</table>\n<p class=cap>Reference: the matrix case. Full-scale values are divided by λ³ (forces) or λ (width), λ = " +
             fmtg(lam, 4) + ".</p>\n";
    }
    h += "</div>\n<h2>All cases</h2>\n<table><tr><th class=l>case</th><th class=l>manoeuvre</th><th>V [m/s]</th><th>X "
         "[N]</th><th>Y [N]</th>"
         "<th>N [N m]</th><th>X breaking [N]</th><th>X clearing [N]</th><th>X buoyancy [N]</th><th>channel width "
         "[m]</th><th>µs/step</th></tr>\n";
    // In the order of the case ids (the jobs run longest first).
    std::vector<const job*> listed;
    for (const auto& j : ix.jobs())
        if (j.write_dir) listed.push_back(&j);
    std::sort(listed.begin(), listed.end(), [](const job* a, const job* b) { return a->id < b->id; });
    for (const job* jp : listed) {
        const job& j = *jp;
        h += fmt::format(
            "<tr><td class=l>{}</td><td "
            "class=l>{}</td><td>{:.3g}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td>"
            "<td>{}</td><td>{:.0f}</td></tr>\n",
            html_escape(j.id), html_escape(j.sc.manoeuvre->type()), j.sc.manoeuvre->nominal_speed(),
            fmtg(j.r.total.X.mean), fmtg(zero_noise(j.r.total.Y.mean, j.r.total.X.mean)),
            fmtg(zero_noise(j.r.total.N.mean, j.r.total.X.mean * j.sc.model.hull.length)), fmtg(j.r.breaking.X.mean),
            fmtg(j.r.clearing.X.mean), fmtg(j.r.buoyancy.X.mean),
            j.r.channel_width_mean > 0 ? fmtg(j.r.channel_width_mean) : "—", 1e6 * j.r.wall_time_per_step);
    }
    h += "</table>\n<p class=cap>Every case's run directory (timeseries.csv, summary.json, waterline_loads.csv, channel.json/svg) is in "
         "<code>runs/</code> beside this file; results.json has the same numbers.</p>\n";
    // A self-check for browsers (the `validation` test reads it): every figure must have drawn content.
    h += R"(<script>
(function(){
  var figs=document.querySelectorAll('svg.figure'), ok=0, bad=[];
  for(var i=0;i<figs.length;i++){
    var g=figs[i].querySelector('g.data'), n=0;
    if(g){var els=g.querySelectorAll('polyline,polygon,circle,line');
      for(var k=0;k<els.length;k++){var b=els[k].getBBox(); if(b.width>0||b.height>0) n++;}}
    if(n>0) ok++; else bad.push(figs[i].id);
  }
  var t=document.querySelectorAll('#fig7 table tr').length>1;
  if(t) ok++; else bad.push('fig7');
  var total=figs.length+1;
  var p=document.getElementById('figure-check');
  p.textContent='figure check: '+ok+'/'+total+' figures have drawn content'+(bad.length?' (empty: '+bad.join(', ')+')':'');
  document.body.setAttribute('data-figures-ok', ok+'/'+total);
})();
</script>
<script>
(function(){
  /* Rendered geometry: each legend (text included) outside the plot frame, every marker inside it. */
  var figs=document.querySelectorAll('svg.figure'), ok=0, bad=[];
  for(var i=0;i<figs.length;i++){
    var f=figs[i].querySelector('rect.frame').getBBox(), lg=figs[i].querySelector('g.legend'), good=true;
    if(lg&&lg.childNodes.length){var b=lg.getBBox();
      if(!(b.x>=f.x+f.width||b.x+b.width<=f.x||b.y>=f.y+f.height||b.y+b.height<=f.y)) good=false;}
    var cs=figs[i].querySelectorAll('g.data circle');
    for(var k=0;k<cs.length;k++){var c=cs[k].getBBox();
      if(c.x<f.x-0.01||c.y<f.y-0.01||c.x+c.width>f.x+f.width+0.01||c.y+c.height>f.y+f.height+0.01) good=false;}
    if(good) ok++; else bad.push(figs[i].id);
  }
  document.body.setAttribute('data-legends-ok', ok+'/'+figs.length);
  document.body.setAttribute('data-legends-bad', bad.join(','));
})();
</script>
</body></html>
)";
    return h;
}

}  // namespace ihi::cli::validate
