//! `dual-euler render`: the 3C manipulator in each configuration, side by side, from one fixed
//! oblique view (as the paper's Figure 3), as SVG (plotters). The geometry comes from
//! [`ThreeC::frames`]; this module only projects and draws it.

use dual_euler::ThreeC;
use dual_euler::three_c::Joints;
use nalgebra::{Isometry3, Point3, Vector3};
use plotters::prelude::*;
use std::path::Path;

/// One configuration to draw, with the title above it and the lines of text below it.
pub struct Figure {
    /// The joint values.
    pub joints: Joints<f64>,
    /// The title, e.g. `solution 1`.
    pub title: String,
    /// Notes printed under the joint values (e.g. why a solution is dropped).
    pub notes: Vec<String>,
}

const LINK: RGBColor = RGBColor(40, 40, 40);
const SLIDE: RGBColor = RGBColor(230, 120, 20);
const AXIS: RGBColor = RGBColor(120, 120, 200);
const TRIAD: [RGBColor; 3] = [
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(31, 119, 180),
];

/// The robot's `(x, y, z)`, z up, in plotters' 3D coordinates, whose second axis is drawn up:
/// a cyclic permutation, so the picture is not mirrored.
fn to_plot(p: &Point3<f64>) -> (f64, f64, f64) {
    (p.y, p.z, p.x)
}

fn origin(f: &Isometry3<f64>) -> Point3<f64> {
    f.translation.vector.into()
}

fn axis_of(f: &Isometry3<f64>, k: usize) -> Vector3<f64> {
    f.rotation * Vector3::ith(k, 1.0)
}

/// Everything drawn for one configuration, in robot coordinates.
struct Scene {
    /// `(from, to, color, width)`.
    segments: Vec<(Point3<f64>, Point3<f64>, RGBColor, u32)>,
    joints: Vec<Point3<f64>>,
    labels: Vec<(Point3<f64>, String)>,
}

fn scene(robot: &ThreeC<f64>, j: &Joints<f64>, reach: f64) -> Scene {
    let f = robot.frames(j);
    let mut segments = vec![];
    let mut labels = vec![];
    let prev = [f.base, f.links[0], f.links[1]];
    for (i, before) in prev.iter().enumerate() {
        // Joint axis i: the z axis of F_(i-1), drawn past both the frame and the slid joint.
        let (o, j_o) = (origin(before), origin(&f.joints[i]));
        let z = axis_of(before, 2);
        let along = z.dot(&(j_o - o));
        let (lo, hi) = (along.min(0.0) - 0.2 * reach, along.max(0.0) + 0.2 * reach);
        segments.push((o + z * lo, o + z * hi, AXIS, 1));
        labels.push((o + z * hi, format!("J{}", i + 1)));
        // The slide along the axis, then the link (common normal) to the next axis.
        segments.push((o, j_o, SLIDE, 4));
        segments.push((j_o, origin(&f.links[i]), LINK, 4));
    }
    let tool_o = origin(&f.tool);
    segments.push((origin(&f.links[2]), tool_o, LINK, 3));
    for (frame, name) in [(&f.base, "base"), (&f.tool, "tool")] {
        let o = origin(frame);
        for (k, color) in TRIAD.iter().enumerate() {
            segments.push((o, o + axis_of(frame, k) * 0.18 * reach, *color, 2));
        }
        labels.push((o - axis_of(frame, 2) * 0.08 * reach, name.to_string()));
    }
    Scene {
        segments,
        joints: f.joints.iter().map(origin).collect(),
        labels,
    }
}

fn fmt3(v: [f64; 3], degrees: bool) -> String {
    v.map(|x| {
        if degrees {
            format!("{:.2}°", crate::units::angle_out(x, true))
        } else {
            format!("{x:.4}")
        }
    })
    .join(", ")
}

/// Draws every figure side by side into an SVG file.
pub fn robot_svg(
    robot: &ThreeC<f64>,
    figures: &[Figure],
    path: &Path,
    degrees: bool,
) -> Result<(), String> {
    if figures.is_empty() {
        return Err("render: no configuration to draw".into());
    }
    // One scale for every panel, so the configurations can be compared: a cube around all
    // the points of all the configurations.
    let mut pts: Vec<Point3<f64>> = vec![];
    for fig in figures {
        let f = robot.frames(&fig.joints);
        pts.push(origin(&f.base));
        pts.push(origin(&f.tool));
        pts.extend(f.joints.iter().map(origin));
        pts.extend(f.links.iter().map(origin));
    }
    if pts.iter().any(|p| !p.coords.iter().all(|x| x.is_finite())) {
        return Err("render: the configuration is not finite".into());
    }
    let lo = pts
        .iter()
        .fold(Vector3::repeat(f64::INFINITY), |a, p| a.inf(&p.coords));
    let hi = pts
        .iter()
        .fold(Vector3::repeat(f64::NEG_INFINITY), |a, p| a.sup(&p.coords));
    let center = (lo + hi) / 2.0;
    let reach = (hi - lo).amax().max(1e-9);
    let half = 0.75 * reach;
    let scenes: Vec<Scene> = figures
        .iter()
        .map(|f| scene(robot, &f.joints, reach))
        .collect();
    // Keep the view inside the cube: axis lines and triads may reach past the chain's points.
    let clamp = |p: &Point3<f64>| {
        let c = p.coords - center;
        Point3::from(center + c.map(|x| x.clamp(-half, half)))
    };

    let width = 520 * figures.len() as u32;
    let root = SVGBackend::new(path, (width, 600)).into_drawing_area();
    let err = |e: DrawingAreaErrorKind<_>| format!("render {}: {e:?}", path.display());
    root.fill(&WHITE).map_err(err)?;
    let panels = root.split_evenly((1, figures.len()));
    for ((area, fig), sc) in panels.iter().zip(figures).zip(&scenes) {
        let (top, bottom) = area.split_vertically(500);
        let c = to_plot(&Point3::from(center));
        let mut chart = ChartBuilder::on(&top)
            .caption(&fig.title, ("sans-serif", 20))
            .margin(8)
            .build_cartesian_3d(
                c.0 - half..c.0 + half,
                c.1 - half..c.1 + half,
                c.2 - half..c.2 + half,
            )
            .map_err(err)?;
        chart.with_projection(|mut p| {
            p.yaw = 0.6;
            p.pitch = 0.35;
            p.scale = 0.85;
            p.into_matrix()
        });
        // Tick labels name the robot's axes (the plot's axes are a permutation of them).
        let (fx, fy, fz) = (
            |v: &f64| format!("y {v:.0}"),
            |v: &f64| format!("z {v:.0}"),
            |v: &f64| format!("x {v:.0}"),
        );
        chart
            .configure_axes()
            .light_grid_style(RGBColor(240, 240, 240))
            .bold_grid_style(RGBColor(225, 225, 225))
            .axis_panel_style(RGBColor(250, 250, 250))
            .max_light_lines(2)
            .x_labels(4)
            .y_labels(4)
            .z_labels(4)
            .x_formatter(&fx)
            .y_formatter(&fy)
            .z_formatter(&fz)
            .label_style(
                ("sans-serif", 11)
                    .into_font()
                    .color(&RGBColor(130, 130, 130)),
            )
            .draw()
            .map_err(err)?;
        // Zero-length pieces (a link with a = 0, a joint at d = 0) have nothing to draw.
        for (a, b, color, w) in sc
            .segments
            .iter()
            .filter(|(a, b, _, _)| (b - a).norm() > 1e-9 * reach)
        {
            chart
                .draw_series(LineSeries::new(
                    [to_plot(&clamp(a)), to_plot(&clamp(b))],
                    color.stroke_width(*w),
                ))
                .map_err(err)?;
        }
        chart
            .draw_series(
                sc.joints
                    .iter()
                    .map(|p| Circle::new(to_plot(p), 5, SLIDE.filled())),
            )
            .map_err(err)?;
        chart
            .draw_series(sc.labels.iter().map(|(p, s)| {
                Text::new(
                    s.clone(),
                    to_plot(&clamp(p)),
                    ("sans-serif", 14).into_font(),
                )
            }))
            .map_err(err)?;
        let unit = if degrees { "" } else { " (rad)" };
        let mut lines = vec![
            format!("theta{unit} = {}", fmt3(fig.joints.angles, degrees)),
            format!("d = {}", fmt3(fig.joints.slides, false)),
        ];
        lines.extend(fig.notes.iter().cloned());
        lines.push("frames: x red, y green, z blue; orange: slides; black: links".into());
        for (k, line) in lines.iter().enumerate() {
            bottom
                .draw_text(
                    line,
                    &("sans-serif", 16).into_font().color(&BLACK),
                    (20, 10 + 24 * k as i32),
                )
                .map_err(err)?;
        }
    }
    root.present().map_err(err)?;
    Ok(())
}
