//! Which part of a campaign this process runs: `--shard I/N`, or the index an array job's
//! engine gives each task (Slurm job arrays, Kubernetes Indexed Jobs, AWS Batch array
//! jobs). Run `k` of the manifest belongs to shard `k mod N`.

use crawler_twin::{Error, Result};

/// Shard `index` of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// This shard, `0..count`.
    pub index: usize,
    /// How many there are.
    pub count: usize,
}

impl Shard {
    /// The whole campaign.
    pub const ALL: Self = Self { index: 0, count: 1 };

    /// Whether the run at `position` in the manifest is this shard's.
    pub fn holds(&self, position: usize) -> bool {
        position % self.count == self.index
    }

    /// `I/N`.
    pub fn parse(text: &str) -> Result<Self> {
        let (index, count) = text
            .split_once('/')
            .ok_or_else(|| Error::setting(format!("--shard {text}"), "I/N, e.g. 0/4"))?;
        let number = |part: &str| {
            part.trim()
                .parse::<usize>()
                .map_err(|_| Error::setting(format!("--shard {text}"), "I/N: whole numbers"))
        };
        Self::new(number(index)?, number(count)?, &format!("--shard {text}"))
    }

    fn new(index: usize, count: usize, source: &str) -> Result<Self> {
        if count == 0 || index >= count {
            return Err(Error::setting(
                source,
                format!("shard {index} of {count}: needs 0 <= I < N"),
            ));
        }
        Ok(Self { index, count })
    }

    /// The shard `--shard` names, else the one the environment's array job gives, with
    /// `shards` (`--shards N`) for the engines that do not say how many tasks there are;
    /// the whole campaign when neither says.
    pub fn choose(
        explicit: Option<&str>,
        shards: Option<usize>,
        env: impl Fn(&str) -> Option<String>,
    ) -> Result<Self> {
        if let Some(text) = explicit {
            return Self::parse(text);
        }
        let number = |name: &str| -> Result<Option<usize>> {
            env(name)
                .map(|v| {
                    v.trim()
                        .parse::<usize>()
                        .map_err(|_| Error::setting(name, format!("{v:?} is not a whole number")))
                })
                .transpose()
        };
        if let Some(task) = number("SLURM_ARRAY_TASK_ID")? {
            // Slurm numbers tasks from the array's lowest index (`--array=1-8` starts at 1).
            let min = number("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
            let count = match (shards, number("SLURM_ARRAY_TASK_COUNT")?) {
                (Some(n), _) | (None, Some(n)) => n,
                (None, None) => {
                    return Err(Error::setting(
                        "SLURM_ARRAY_TASK_ID",
                        "set, but not SLURM_ARRAY_TASK_COUNT: give --shards N",
                    ));
                }
            };
            return Self::new(task.saturating_sub(min), count, "SLURM_ARRAY_TASK_ID");
        }
        for name in ["JOB_COMPLETION_INDEX", "AWS_BATCH_JOB_ARRAY_INDEX"] {
            if let Some(index) = number(name)? {
                let count = shards.ok_or_else(|| {
                    Error::setting(name, "set: give --shards N, the number of tasks")
                })?;
                return Self::new(index, count, name);
            }
        }
        match shards {
            Some(_) => Err(Error::setting(
                "--shards",
                "no array job's index in the environment (SLURM_ARRAY_TASK_ID, \
                 JOB_COMPLETION_INDEX, AWS_BATCH_JOB_ARRAY_INDEX): give --shard I/N",
            )),
            None => Ok(Self::ALL),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn env(pairs: &[(&str, &str)]) -> impl Fn(&str) -> Option<String> {
        let pairs: Vec<(String, String)> = pairs
            .iter()
            .map(|(k, v)| ((*k).to_owned(), (*v).to_owned()))
            .collect();
        move |name| {
            pairs
                .iter()
                .find(|(k, _)| k == name)
                .map(|(_, v)| v.clone())
        }
    }

    #[test]
    fn a_shard_comes_from_the_flag_or_the_array_jobs_environment() {
        let none = env(&[]);
        assert_eq!(
            Shard::choose(Some("1/3"), None, &none).expect("flag"),
            Shard { index: 1, count: 3 }
        );
        assert_eq!(Shard::choose(None, None, &none).expect("all"), Shard::ALL);
        let slurm = env(&[
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
        ]);
        assert_eq!(
            Shard::choose(None, None, &slurm).expect("slurm"),
            Shard { index: 2, count: 4 }
        );
        let k8s = env(&[("JOB_COMPLETION_INDEX", "0")]);
        assert_eq!(
            Shard::choose(None, Some(2), &k8s).expect("k8s"),
            Shard { index: 0, count: 2 }
        );
        let aws = env(&[("AWS_BATCH_JOB_ARRAY_INDEX", "5")]);
        assert_eq!(
            Shard::choose(None, Some(8), &aws).expect("aws"),
            Shard { index: 5, count: 8 }
        );
    }

    #[test]
    fn a_shard_that_cannot_be_told_says_why() {
        for (explicit, shards, pairs, expected) in [
            (Some("2/2"), None, vec![], "0 <= I < N"),
            (Some("a/2"), None, vec![], "whole numbers"),
            (
                None,
                None,
                vec![("JOB_COMPLETION_INDEX", "1")],
                "--shards N",
            ),
            (None, Some(2), vec![], "--shard I/N"),
            (
                None,
                None,
                vec![("SLURM_ARRAY_TASK_ID", "x")],
                "not a whole number",
            ),
        ] {
            let err = Shard::choose(explicit, shards, env(&pairs)).expect_err(expected);
            assert!(err.to_string().contains(expected), "{err}");
        }
        assert!(Shard { index: 1, count: 3 }.holds(4));
        assert!(!Shard { index: 1, count: 3 }.holds(3));
    }
}
