//! How to read the lines `episode` and `regress` print: shown by their `--help` and in
//! docs/outputs.md, so a reader never has to guess what a column means. The lines themselves
//! are written by `sim::episode_report` and `jobs::regression_report`.

/// What `episode`'s response lines say, column by column.
pub const EPISODE: &str = "\
How to read the output:
  Each line is one robot response the oracle judged, in time order:
    <t> s  human -> <frame>  task asks <expected>  robot <what it did>  <verdict>
  human -> the frame (its position, cm) the human's hand was reaching for just before t,
           or `-` when it reached for none.
  task asks  what the task logic asked of the robot at that moment: cooperative (help carry
           the large frame the human reaches for), complementary (take a small frame the
           human is not taking) or inhibition (do nothing, withdraw from any approach).
  robot    what the robot did: grasped a large frame (cooperative), grasped a small frame
           (complementary), withdrew from <frame> (left an approach before grasping: an
           inhibitory response), or did nothing (a response it owed and never gave).
  verdict  ok, or WRONG with the oracle's reason. A withdrawal is ok whenever the task does not
           ask for that frame, so `task asks cooperative` beside `robot withdrew` is a right
           answer: the robot gave up a frame the human was not asking help with.
  The counts line is the paper's Table 1 columns: grasps of large frames, small frames the robot
  packed, small frames the human packed, and withdrawals; every judged response, withdrawals and
  missing ones included, is one line above, so there can be more responses than frames.";

/// What `regress`'s per-layout lines say.
pub const REGRESS: &str = "\
How to read the output:
  One line per layout:
    <scenario> <layout>  responses <n> (<g> grasps, <w> withdrawals, <m> missing), wrong <k>,
    packed <p>/<frames>  ok|WRONG
  responses counts every response the oracle judged: grasps of frames, withdrawals from an
  approach (inhibitory responses) and responses owed but never given, so it can exceed the
  frames. Each wrong response follows on its own line with its time and the oracle's reason.
  The table after the lines sums the layouts by their frame counts like the paper's Table 1:
  robot coop. (grasps of large frames), robot comp. (small frames the robot packed), human small
  (small frames the human packed), robot inhib. (withdrawals), wrong.";
