//! A judged response in the words `neatfield episode` and `regress` print (their `--help`
//! explains them), kept beside the judge so the words follow its verdicts.

use super::judge::{Judgement, Response, RobotResponse};

/// The verb of what the robot did in one response; `frame` names the frame it acted on.
pub fn robot_did(r: &Response, frame: &str) -> String {
    match r.robot {
        RobotResponse::Cooperative => format!("grasped the large frame at {frame}"),
        RobotResponse::Complementary => format!("grasped the small frame at {frame}"),
        RobotResponse::Withdrawal => format!("withdrew from {frame}"),
        RobotResponse::None => "did nothing".to_string(),
    }
}

/// "g grasps, w withdrawals, m missing" of an episode's responses.
pub fn response_kinds(j: &Judgement) -> String {
    let count = |f: fn(&RobotResponse) -> bool| j.responses.iter().filter(|r| f(&r.robot)).count();
    format!(
        "{} grasps, {} withdrawals, {} missing",
        count(|r| matches!(r, RobotResponse::Cooperative | RobotResponse::Complementary)),
        count(|r| matches!(r, RobotResponse::Withdrawal)),
        count(|r| matches!(r, RobotResponse::None))
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::oracle::{Counts, Expected};

    fn response(robot: RobotResponse) -> Response {
        Response {
            t: 1.0,
            human_target: None,
            expected: Expected::Inhibition,
            robot,
            object: Some(0),
            correct: true,
            reason: None,
        }
    }

    #[test]
    fn grasps_of_either_kind_count_together_and_missing_ones_apart() {
        let j = Judgement {
            responses: [
                RobotResponse::Cooperative,
                RobotResponse::Complementary,
                RobotResponse::Withdrawal,
                RobotResponse::None,
                RobotResponse::None,
            ]
            .into_iter()
            .map(response)
            .collect(),
            counts: Counts::default(),
            wrong: 0,
            yield_delays: vec![],
        };
        assert_eq!(response_kinds(&j), "2 grasps, 1 withdrawals, 2 missing");
        assert_eq!(robot_did(&j.responses[2], "10 cm"), "withdrew from 10 cm");
        assert_eq!(robot_did(&j.responses[3], "-"), "did nothing");
    }
}
