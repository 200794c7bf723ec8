//! A judged response in the words `neatfield episode` and `regress` print (their `--help`
//! explains them), kept beside the judge so the words follow its verdicts.

use super::judge::{Judgement, Response, RobotResponse};
use super::label::{NO_RESPONSE, WITHDRAWAL};

/// The verb of what the robot did in one packing response; `frame` names the frame it acted on.
pub fn robot_did(r: &Response, frame: &str) -> String {
    if r.robot == RobotResponse::Cooperative.label() {
        format!("grasped the large frame at {frame}")
    } else if r.robot == RobotResponse::Complementary.label() {
        format!("grasped the small frame at {frame}")
    } else {
        shared_did(r, frame).unwrap_or_else(|| format!("{} {frame}", r.robot))
    }
}

/// The words of the responses every task shares: a withdrawal and a missing response.
pub fn shared_did(r: &Response, frame: &str) -> Option<String> {
    match r.robot.as_ref() {
        WITHDRAWAL => Some(format!("withdrew from {frame}")),
        NO_RESPONSE => Some("did nothing".to_string()),
        _ => None,
    }
}

/// "g grasps, w withdrawals, m missing" of an episode's responses: every response that is
/// neither a withdrawal nor missing is a grasp.
pub fn response_kinds(j: &Judgement) -> String {
    let count = |label: &str| j.responses.iter().filter(|r| r.robot == label).count();
    let (withdrawals, missing) = (count(WITHDRAWAL), count(NO_RESPONSE));
    format!(
        "{} grasps, {withdrawals} withdrawals, {missing} missing",
        j.responses.len() - withdrawals - missing
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::oracle::{Expected, Tally};

    fn response(robot: RobotResponse) -> Response {
        Response {
            t: 1.0,
            human_target: None,
            expected: Expected::Inhibition.label(),
            robot: robot.label(),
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
            counts: Tally::default(),
            wrong: 0,
            yield_delays: vec![],
        };
        assert_eq!(response_kinds(&j), "2 grasps, 1 withdrawals, 2 missing");
        assert_eq!(robot_did(&j.responses[2], "10 cm"), "withdrew from 10 cm");
        assert_eq!(robot_did(&j.responses[3], "-"), "did nothing");
    }
}
