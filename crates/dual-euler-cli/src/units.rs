//! The one place where angles change unit: [`angle_in`] for every angle a surface reads (typed
//! on the command line, in a request, in a CSV) and [`angle_out`] for every angle it writes
//! (answers, tables, CSV cells, plots, pictures). The library works in radians.
//!
//! The unit of a surface: `--degrees` for rotations and screws; for a 3C robot, the robot
//! file's `degrees` ([`robot_degrees`]): its angles are in the file's unit everywhere (joint
//! angles in and out, `--start`, labels), and `--degrees` with a robot in radians is refused.

/// An angle read in degrees (when `degrees`) or radians, in radians.
pub fn angle_in(x: f64, degrees: bool) -> f64 {
    if degrees { x.to_radians() } else { x }
}

/// An angle in radians, written in degrees (when `degrees`) or radians.
pub fn angle_out(x: f64, degrees: bool) -> f64 {
    if degrees { x.to_degrees() } else { x }
}

/// The unit of a robot's angles: the description's `degrees`, checked against the command
/// line's `--degrees` (`flag`). A robot in degrees is read and written in degrees with or
/// without the flag; the flag with a robot in radians is refused (the file would say one unit
/// and the command line another).
pub fn robot_degrees(file_degrees: bool, flag: bool, what: &str) -> Result<bool, String> {
    if flag && !file_degrees {
        return Err(format!(
            "{what} gives its angles in radians (no `degrees = true`), and --degrees asks for \
             degrees: a robot's angles are in its file's unit on every surface; drop --degrees, \
             or set `degrees = true` in the file (and its angles in degrees)"
        ));
    }
    Ok(file_degrees)
}
