// Figures 1-3 of the paper: generations vs population/parents, tolerance, noise.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include "evoik/robot_file.hpp"
#include "experiments.hpp"

namespace evoik::bench {

std::vector<Tolerance> FiguresConfig::default_tolerances() {
  std::vector<Tolerance> t;
  for (double p : {10.0, 5.0, 2.0, 1.0, 0.5, 0.2, 0.1, 0.05, 0.02, 0.01}) t.push_back({p, p / 2});
  return t;
}

std::vector<double> FiguresConfig::default_noises(double step) {
  std::vector<double> v;
  const int n = static_cast<int>(std::floor(2.0 / step + 1e-9));
  for (int i = 0; i <= n; ++i) v.push_back(std::round(i * step * 1e6) / 1e6);
  return v;
}

namespace {


TrialStats batch_point(const RobotModel& robot, const RunConfig& run, Method method, int m, int u, const Tolerance& tol,
                       double noise, const std::vector<ProblemSetup>& problems) {
  SolverOptions o = run_options(run, method);
  o.population = m;
  o.parents = u;
  o.tolerance_position_mm = tol.position_mm;
  o.tolerance_orientation_deg = tol.orientation_deg;
  if (method == Method::Paper) o.noise = noise;  // (the evoik method adds none, and refuses another)
  o.max_generations = run.max_generations;
  Solver solver(robot, o, make_backend(run.backend, 0));
  TrialStats s;
  add_results(s, solver.robot(), solver.solve_batch(problems), problems, tol);
  return s;
}

}  // namespace

std::vector<FigurePoint> run_figures(const FiguresConfig& c) {
  std::vector<FigurePoint> out;
  const std::vector<Tolerance> tols = c.tolerances.empty() ? FiguresConfig::default_tolerances() : c.tolerances;
  const std::vector<double> noises = c.noises.empty() ? FiguresConfig::default_noises(0.1) : c.noises;
  std::map<std::string, RobotModel> robots;
  std::map<std::string, std::vector<ProblemSetup>> problems;
  auto get = [&](const std::string& name) -> std::pair<const RobotModel*, const std::vector<ProblemSetup>*> {
    auto it = robots.find(name);
    if (it == robots.end()) {
      it = robots.emplace(name, load_robot(name)).first;
      problems[name] = trial_problems(make_targets(it->second, c.targets, c.run.seed), c.seeds, it->second.home());
    }
    return {&it->second, &problems[name]};
  };
  const SolverOptions defaults;
  for (Method method : c.run.methods) {
    const std::string mname = to_string(method);
    if (c.fig1) {
      auto [robot, probs] = get(c.fig1_robot);
      std::size_t count = 0;
      for (int m : c.populations)
        for (int u : c.parents)
          if (u <= m) ++count;
      Progress progress("[figures] fig1 " + c.fig1_robot + " " + mname, count);
      for (int m : c.populations)
        for (int u : c.parents) {
          if (u > m) continue;
          FigurePoint p{1, c.fig1_robot, mname, m, u, 1.0, 0.5, defaults.noise, {}};
          p.stats = batch_point(*robot, c.run, method, m, u, paper_tolerance(), defaults.noise, *probs);
          out.push_back(std::move(p));
          progress.step();
        }
    }
    if (c.fig2) {
      Progress progress("[figures] fig2 " + mname, c.robots.size() * tols.size());
      for (const std::string& name : c.robots) {
        auto [robot, probs] = get(name);
        for (const Tolerance& t : tols) {
          FigurePoint p{2, name, mname, 24, 4, t.position_mm, t.orientation_deg, defaults.noise, {}};
          p.stats = batch_point(*robot, c.run, method, 24, 4, t, defaults.noise, *probs);
          out.push_back(std::move(p));
          progress.step();
        }
      }
    }
    if (c.fig3 && method == Method::Paper) {  // (noise is the paper method's: the evoik method adds none)
      Progress progress("[figures] fig3 " + mname, c.robots.size() * noises.size());
      for (const std::string& name : c.robots) {
        auto [robot, probs] = get(name);
        for (double sigma : noises) {
          FigurePoint p{3, name, mname, 24, 4, 1.0, 0.5, sigma, {}};
          p.stats = batch_point(*robot, c.run, method, 24, 4, paper_tolerance(), sigma, *probs);
          out.push_back(std::move(p));
          progress.step();
        }
      }
    }
  }
  return out;
}

nlohmann::json figures_json(const std::vector<FigurePoint>& points) {
  nlohmann::json o = {{"fig1", nlohmann::json::array()}, {"fig2", nlohmann::json::array()}, {"fig3", nlohmann::json::array()}};
  for (const FigurePoint& p : points) {
    const TrialStats& s = p.stats;
    nlohmann::json j = {{"robot", p.robot},
                        {"method", p.method},
                        {"population", p.population},
                        {"parents", p.parents},
                        {"tolerance_position_mm", p.tol_pos_mm},
                        {"tolerance_orientation_deg", p.tol_ori_deg},
                        {"noise", p.noise},
                        {"trials", s.trials},
                        {"successes", s.successes},
                        {"success_rate", json_num(s.success_rate())},
                        {"mean_generations", json_num(mean(s.generations))},
                        {"median_generations", json_num(median(s.generations))},
                        {"p95_generations", json_num(percentile(s.generations, 95))}};
    o["fig" + std::to_string(p.figure)].push_back(j);
  }
  return o;
}

std::string figure_csv(const std::vector<FigurePoint>& points, int figure) {
  std::ostringstream s;
  s << "figure,robot,method,population,parents,tolerance_position_mm,tolerance_orientation_deg,noise,trials,successes,"
       "success_rate,mean_generations,median_generations,p95_generations\n";
  for (const FigurePoint& p : points) {
    if (p.figure != figure) continue;
    const TrialStats& t = p.stats;
    s << p.figure << ',' << p.robot << ',' << p.method << ',' << p.population << ',' << p.parents << ','
      << csv_num(p.tol_pos_mm) << ',' << csv_num(p.tol_ori_deg) << ',' << csv_num(p.noise) << ',' << t.trials << ','
      << t.successes << ',' << csv_num(t.success_rate()) << ',' << csv_num(mean(t.generations)) << ','
      << csv_num(median(t.generations)) << ',' << csv_num(percentile(t.generations, 95)) << '\n';
  }
  return s.str();
}

bool gnuplot_available(std::string* version) {
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) return false;
  if (version) {
    version->clear();
    if (FILE* f = popen("gnuplot --version 2>/dev/null", "r")) {
      char buf[256];
      while (std::fgets(buf, sizeof buf, f)) *version += buf;
      pclose(f);
    }
    while (!version->empty() && (version->back() == '\n' || version->back() == '\r')) version->pop_back();
  }
  return true;
}

namespace {

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

struct Series {
  std::string title;
  std::vector<std::pair<double, double>> xy;
};

/// A self-contained gnuplot script: data in datablocks, PNG next to it.
std::string gnuplot_script(const std::string& png, const std::string& title, const std::string& xlabel,
                           const std::string& ylabel, const std::string& extra, const std::vector<Series>& series) {
  std::ostringstream s;
  s << "# generated by evoik-bench; run: gnuplot " << png.substr(0, png.size() - 4) << ".gp\n"
    << "if (strstrt(GPVAL_TERMINALS, 'pngcairo') > 0) {\n"
    << "  set terminal pngcairo size 960,600 enhanced font 'sans,11'\n"
    << "} else {\n"
    << "  set terminal png size 960,600\n"
    << "}\n"
    << "set output '" << png << "'\n"
    << "set title \"" << title << "\"\n"
    << "set xlabel \"" << xlabel << "\"\n"
    << "set ylabel \"" << ylabel << "\"\n"
    << "set grid\n"
    << "set key outside right top box spacing 1.2 width 1\n"
    << extra;
  for (std::size_t i = 0; i < series.size(); ++i) {
    s << "$s" << i << " << EOD\n";
    for (const auto& [x, y] : series[i].xy)
      if (std::isfinite(x) && std::isfinite(y)) s << x << ' ' << y << '\n';
    s << "EOD\n";
  }
  s << "plot ";
  for (std::size_t i = 0; i < series.size(); ++i)
    s << (i ? ", \\\n     " : "") << "$s" << i << " using 1:2 with linespoints lw 2 pt " << (i % 12) + 1 << " title \""
      << series[i].title << "\"";
  s << "\n";
  return s.str();
}

}  // namespace

std::vector<std::string> write_figures(const std::vector<FigurePoint>& points, const std::string& dir,
                                       std::string* message) {
  std::vector<std::string> pngs;
  ensure_dir(dir);
  std::string version;
  const bool have_gnuplot = gnuplot_available(&version);
  std::string msg = have_gnuplot ? "" : "gnuplot not found on PATH (Debian: apt-get install gnuplot-nox): CSV and .gp scripts written, no PNG";
  std::vector<std::string> methods;
  for (const FigurePoint& p : points)
    if (std::find(methods.begin(), methods.end(), p.method) == methods.end()) methods.push_back(p.method);
  const bool several = methods.size() > 1;
  for (int fig = 1; fig <= 3; ++fig) {
    std::vector<const FigurePoint*> pts;
    for (const FigurePoint& p : points)
      if (p.figure == fig) pts.push_back(&p);
    if (pts.empty()) continue;
    const std::string base = "fig" + std::to_string(fig);
    write_file(dir, base + ".csv", figure_csv(points, fig));
    // series keyed by (method, u) for fig 1 and (method, robot) for figs 2, 3, in first-seen order
    std::vector<Series> series;
    std::vector<std::string> keys;
    double ymin = INFINITY, ymax = 0;
    for (const FigurePoint* p : pts) {
      const std::string key = p->method + "|" + (fig == 1 ? std::to_string(p->parents) : p->robot);
      auto it = std::find(keys.begin(), keys.end(), key);
      std::size_t i = static_cast<std::size_t>(it - keys.begin());
      if (it == keys.end()) {
        keys.push_back(key);
        std::string t = fig == 1 ? "u = " + std::to_string(p->parents) : p->robot;
        if (several) t += " (" + p->method + ")";
        series.push_back({t, {}});
        i = series.size() - 1;
      }
      const double x = fig == 1 ? p->population : fig == 2 ? p->tol_pos_mm : p->noise;
      const double y = mean(p->stats.generations);
      if (std::isfinite(y)) {
        ymin = std::min(ymin, y);
        ymax = std::max(ymax, y);
      }
      series[i].xy.push_back({x, y});
    }
    const std::string method_text = several ? "methods " + methods[0] + ", " + methods[1] : methods[0] + " method";
    const FigurePoint& p0 = *pts.front();
    const std::string trials = std::to_string(p0.stats.trials) + " trials per point";
    std::string title, xlabel, ylabel = "mean generations (trials at the cap count as the cap)", extra;
    const bool logy = ymin > 0 && ymax / ymin > 20;
    if (logy) extra += "set logscale y\n";
    if (fig == 1) {
      title = "Figure 1: convergence vs. threads configuration, " + p0.robot + ", " + method_text + ", 1 mm / 0.5 deg, " + trials;
      xlabel = "population m (Jacobian estimates per generation)";
      extra += "set logscale x 2\nset xtics (1, 2, 4, 8, 12, 24, 48, 96)\n";
    } else if (fig == 2) {
      title = "Figure 2: convergence vs. accuracy, m = 24, u = 4, " + method_text + ", " + trials;
      xlabel = "position tolerance, mm (orientation tolerance = half of it, in degrees)";
      extra += "set logscale x\nset xrange [*:*] reverse\n";
    } else {
      title = "Figure 3: convergence vs. white noise, m = 24, u = 4, 1 mm / 0.5 deg, " + method_text + ", " + trials;
      xlabel = "standard deviation of the Jacobian noise, sigma";
    }
    write_file(dir, base + ".gp", gnuplot_script(base + ".png", title, xlabel, ylabel, extra, series));
    if (have_gnuplot) {
      const std::string cmd = "cd " + shell_quote(dir) + " && gnuplot " + base + ".gp 2>" + base + ".gnuplot.log";
      if (std::system(cmd.c_str()) == 0) {
        pngs.push_back(base + ".png");
        std::error_code ec;
        const auto log = std::filesystem::path(dir) / (base + ".gnuplot.log");
        if (std::filesystem::exists(log, ec) && std::filesystem::file_size(log, ec) == 0) std::filesystem::remove(log, ec);
      } else {
        msg += (msg.empty() ? "" : "; ") + std::string("gnuplot failed on ") + base + ".gp (see " + base + ".gnuplot.log)";
      }
    }
  }
  if (message) *message = msg;
  return pngs;
}

}  // namespace evoik::bench
