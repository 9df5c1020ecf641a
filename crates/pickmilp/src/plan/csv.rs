//! The trajectory as CSV, for spreadsheets, plots and robot controllers: one row per gripper
//! and step, with the time, the gripper's centre, what it does and the delivery concerned.

use super::Plan;
use crate::scene::Scene;

/// The header of [`Plan::trajectory_csv`].
pub const TRAJECTORY_CSV_HEADER: &str = "time_s,step,gripper,x_m,y_m,z_m,action,delivery";

impl Plan {
    /// The trajectory as CSV ([`TRAJECTORY_CSV_HEADER`], then one row per step and gripper, in
    /// step order and the scene's gripper order): positions in metres to the micrometre, the
    /// action as in the plan file (`move`, `pick`, `carry`, `place`), the delivery's name or
    /// nothing. Names are quoted where CSV needs it (the csv crate's rules: a comma, a quote or
    /// a line break).
    pub fn trajectory_csv(&self, scene: &Scene) -> String {
        let mut out = csv::WriterBuilder::new()
            .terminator(csv::Terminator::Any(b'\n'))
            .from_writer(Vec::new());
        let mut rows = vec![TRAJECTORY_CSV_HEADER
            .split(',')
            .map(str::to_owned)
            .collect::<Vec<String>>()];
        for step in &self.steps {
            for (i, state) in step.end_effectors.iter().enumerate() {
                let gripper = scene.end_effectors.get(i).map_or("", |e| e.name.as_str());
                let p = state.position;
                rows.push(vec![
                    format!("{:.3}", step.t as f64 * self.dt),
                    step.t.to_string(),
                    gripper.to_owned(),
                    format!("{:.6}", p.x),
                    format!("{:.6}", p.y),
                    format!("{:.6}", p.z),
                    state.action.name().to_owned(),
                    state.delivery.clone().unwrap_or_default(),
                ]);
            }
        }
        for row in &rows {
            out.write_record(row)
                .expect("writing CSV into memory cannot fail");
        }
        let bytes = out
            .into_inner()
            .expect("flushing CSV into memory cannot fail");
        String::from_utf8(bytes).expect("the fields are UTF-8 strings")
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::Action;
    use crate::plan::PlanStep;
    use crate::scene::presets::default_scene;

    #[test]
    fn one_row_per_step_and_gripper_with_quoted_names() {
        let mut scene = default_scene();
        scene.end_effectors[0].name = "left, \"fast\"".into();
        let mut step = PlanStep::start(&scene);
        let mut plan = crate::plan::plan_of_steps(&scene, vec![step.clone()]);
        step.t = 1;
        step.end_effectors[0].action = Action::Pick;
        step.end_effectors[0].delivery = Some("A".into());
        plan.steps.push(step);
        let csv = plan.trajectory_csv(&scene);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines[0], TRAJECTORY_CSV_HEADER);
        assert_eq!(lines.len(), 3);
        assert_eq!(
            lines[1],
            "0.000,0,\"left, \"\"fast\"\"\",0.400000,0.000000,0.300000,move,"
        );
        assert_eq!(
            lines[2],
            "0.500,1,\"left, \"\"fast\"\"\",0.400000,0.000000,0.300000,pick,A"
        );
    }
}
