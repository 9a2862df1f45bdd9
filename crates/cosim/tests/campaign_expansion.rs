//! The campaign file's expansion into cases (docs/campaigns.md), and its refusals, checked
//! against the documented rules: the cartesian product with the last factor fastest, paired
//! levels moving together, Latin-hypercube strata each holding one sample, seeds that depend
//! only on the campaign seed, the factor and the level.

use std::collections::BTreeSet;
use std::path::Path;

use mvms_cosim::campaign::file::{Catalogue, Distribution, Sampling, ValueKind, MAX_CASES};
use mvms_cosim::campaign::{Campaign, CampaignError};
use proptest::prelude::*;

/// A system with one component `c` whose parameters are p, q and seed, and an output y.
struct OneComponent;

impl Catalogue for OneComponent {
    fn settable(&self, component: &str, _fmu: Option<&Path>, variable: &str) -> Option<Result<(), String>> {
        (component == "c").then(|| {
            if ["p", "q", "seed"].contains(&variable) {
                Ok(())
            } else {
                Err(format!("has no variable {variable}"))
            }
        })
    }
    fn recordable(&self, component: &str, variable: &str) -> Option<Result<(), String>> {
        (component == "c").then(|| if variable == "y" { Ok(()) } else { Err(format!("has no variable {variable}")) })
    }
    fn swappable(&self, component: &str, _fmu: &Path) -> Option<Result<(), String>> {
        (component == "c").then_some(Ok(()))
    }
    fn kind(&self, _component: &str, _fmu: Option<&Path>, variable: &str) -> Option<ValueKind> {
        Some(if variable == "seed" { ValueKind::Integer } else { ValueKind::Real })
    }
}

fn parse(body: &str) -> Result<Campaign, CampaignError> {
    let folder = tempfile::tempdir().unwrap();
    std::fs::write(folder.path().join("system.ssd"), "").unwrap();
    let text = format!("system = \"system.ssd\"\nrecord = [\"c.y\"]\nseed = 11\n{body}");
    Campaign::parse(&folder.path().join("campaign.toml"), text, &|_: &Path| Ok(OneComponent))
}

fn value_of(case: &mvms_cosim::campaign::Case, column: &str) -> String {
    case.columns.iter().find(|(n, _)| n == column).map(|(_, v)| v.clone()).unwrap()
}

#[test]
fn a_grid_is_the_cartesian_product_with_the_last_factor_fastest() {
    let c = parse(
        "[[factor]]\nparameter = \"c.p\"\nvalues = [1.0, 2.0, 3.0]\n\
         [[factor]]\nparameters = [\"c.q\", \"c.seed\"]\nvalues = [[10.0, 5], [20.0, 6]]\n",
    )
    .unwrap();
    let cases = c.cases();
    assert_eq!(cases.len(), 6);
    let seen: Vec<(String, String, String)> =
        cases.iter().map(|k| (value_of(k, "c.p"), value_of(k, "c.q"), value_of(k, "c.seed"))).collect();
    let mut expected = Vec::new();
    for p in ["1.0", "2.0", "3.0"] {
        // Paired levels move together: q = 10 always with seed 5.
        for (q, seed) in [("10.0", "5"), ("20.0", "6")] {
            expected.push((p.to_string(), q.to_string(), seed.to_string()));
        }
    }
    assert_eq!(seen, expected);
    assert_eq!(cases.iter().map(|k| k.id).collect::<Vec<_>>(), (1..=6).collect::<Vec<_>>());
    // Every value a case sets is in its overrides, once.
    assert_eq!(cases[3].overrides.values.len(), 3);
}

#[test]
fn a_case_is_the_same_built_alone_or_with_the_others() {
    let c = parse(
        "[[factor]]\nparameter = \"c.p\"\nvalues = [1.0, 2.0]\n[[factor]]\nseeds = 3\nparameter = \"c.seed\"\n\
         [[factor]]\nparameter = \"c.q\"\ndistribution = \"normal\"\nmean = 1.0\ndeviation = 0.1\n\
         [random]\nsamples = 4\nmethod = \"latin-hypercube\"\n",
    )
    .unwrap();
    let all = c.cases();
    assert_eq!(all.len(), 2 * 3 * 4);
    for case in all.iter().rev() {
        assert_eq!(c.case(case.id).as_ref(), Some(case));
    }
    // A seed depends on its level only: the same level under another p gives the same seed.
    assert_eq!(value_of(&all[0], "c.seed"), value_of(&all[12], "c.seed"));
    let seeds: BTreeSet<String> = all.iter().map(|k| value_of(k, "c.seed")).collect();
    assert_eq!(seeds.len(), 3);
    assert!(seeds.iter().all(|s| s.parse::<i32>().unwrap() >= 0));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: None, ..ProptestConfig::default() })]

    /// Latin hypercube: each of the n equal strata of [low, high) holds exactly one sample.
    #[test]
    fn latin_hypercube_puts_one_sample_in_each_stratum(seed in any::<u64>(), n in 1usize..40, low in -5.0..5.0f64, width in 0.1..10.0f64) {
        let d = Distribution::Uniform { low, high: low + width };
        let mut strata = vec![0; n];
        for s in 0..n {
            let x = mvms_cosim::campaign::expand::random_value(seed, "c.p", d, Sampling::LatinHypercube, s, n);
            prop_assert!(x >= low && x < low + width);
            strata[(((x - low) / width * n as f64) as usize).min(n - 1)] += 1;
        }
        prop_assert!(strata.iter().all(|&k| k == 1), "{:?}", strata);
    }

    /// Monte Carlo: +-x % around a nominal stays inside, and the sample does not depend on how
    /// many samples there are.
    #[test]
    fn monte_carlo_samples_stay_in_their_range_and_do_not_depend_on_the_count(seed in any::<u64>(), s in 0usize..50) {
        let d = Distribution::Relative { nominal: 2500.0, percent: 10.0 };
        let x = mvms_cosim::campaign::expand::random_value(seed, "c.p", d, Sampling::MonteCarlo, s, 50);
        prop_assert!((2250.0..=2750.0).contains(&x));
        prop_assert_eq!(x, mvms_cosim::campaign::expand::random_value(seed, "c.p", d, Sampling::MonteCarlo, s, 500));
    }
}

#[test]
fn the_normal_quantile_matches_known_points() {
    use mvms_cosim::campaign::expand::quantile;
    let d = Distribution::Normal { mean: 1.0, deviation: 2.0 };
    assert_eq!(quantile(d, 0.5), 1.0);
    // Phi^-1(0.975) = 1.959963984540054 (tables; SciPy's norm.ppf gives the same digits).
    assert!((quantile(d, 0.975) - (1.0 + 2.0 * 1.959_963_984_540_054)).abs() < 1e-9);
    assert!(quantile(d, 0.0).is_finite());
}

fn refusal(body: &str) -> String {
    parse(body).unwrap_err().to_string()
}

#[test]
fn malformed_campaign_files_are_refused_with_the_line_and_the_reason() {
    let cases = [
        // (body, the line it is on counting the three lines parse() puts first, the reason)
        ("[[factor]]\nparameter = \"c.nope\"\nvalues = [1.0]\n", 5, "has no variable nope"),
        ("[[factor]]\nparameter = \"d.p\"\nvalues = [1.0]\n", 5, "no component d"),
        (
            "[[requirement]]\nname = \"r\"\nmetric = \"m\"\nmax = 1.0\n[[metric]]\nname = \"m\"\nkind = \"rms\"\nsignal = \"c.y\"\n\
             [[search]]\nname = \"s\"\nparameter = \"c.p\"\nbracket = [3.0, 1.0]\ntolerance = 0.1\nrequirement = \"r\"\n",
            15,
            "is not an interval",
        ),
        (
            "[[factor]]\nparameter = \"c.p\"\ndistribution = \"lognormal\"\nmean = 1.0\n[random]\nsamples = 3\n",
            6,
            "unknown variant `lognormal`, expected one of `uniform`, `normal`, `relative`",
        ),
        ("[[factor]]\nparameter = \"c.p\"\ndistribution = \"normal\"\nmean = 1.0\ndeviation = -1.0\n[random]\nsamples = 3\n", 6, "must be positive"),
        ("[[metric]]\nname = \"m\"\nkind = \"rms\"\nsignal = \"c.z\"\n", 7, "c.z is not recorded"),
        ("[[metric]]\nname = \"m\"\nkind = \"peak\"\nsignal = \"c.y\"\n", 6, "unknown variant `peak`, expected one of `transmissibility`, `rms`, `max_abs`, `fraction_true`"),
        ("stop = \"long\"\n", 4, "invalid type"),
        ("step = -1e-3\n", 4, "step = -0.001 must be a positive, finite number of seconds"),
        ("[[factor]]\nparameter = \"c.p\"\nvalues = [1.0]\ncolour = 3\n", 7, "unknown field `colour`"),
    ];
    for (body, line, reason) in cases {
        let message = refusal(body);
        assert!(message.contains(&format!("campaign.toml: line {line}: ")), "{body}\n=> {message}");
        assert!(message.contains(reason), "{body}\n=> {message}");
    }
}

#[test]
fn case_counts_are_checked_without_overflow_before_any_case_is_built() {
    let message = refusal("[[factor]]\nparameter = \"c.seed\"\nseeds = 4294967296\n");
    assert!(
        message.contains(&format!("4294967296 cases (4294967296 levels, 1 samples), more than the {MAX_CASES}")),
        "{message}"
    );
    let message = refusal(
        "[[factor]]\nparameter = \"c.p\"\ndistribution = \"uniform\"\nlow = 0.0\nhigh = 1.0\n[random]\nsamples = 9223372036854775807\n\
         [[factor]]\nparameter = \"c.seed\"\nseeds = 9223372036854775807\n",
    );
    // (2^63 - 1)^2, which a 64-bit count wraps.
    assert!(message.contains("85070591730234615847396907784232501249 cases"), "{message}");
    // At the cap itself a campaign is accepted, and its last case is built alone.
    let c = parse(&format!("[[factor]]\nparameter = \"c.seed\"\nseeds = {MAX_CASES}\n")).unwrap();
    assert_eq!(c.case_count() as u64, MAX_CASES);
    assert!(c.case(MAX_CASES as i64).is_some());
}

#[test]
fn a_latin_hypercube_campaign_draws_its_strata_once_and_each_case_keeps_its_stratum() {
    let n = 2000;
    let c = parse(&format!(
        "[[factor]]\nparameter = \"c.p\"\ndistribution = \"uniform\"\nlow = 0.0\nhigh = 1.0\n\
         [random]\nsamples = {n}\nmethod = \"latin-hypercube\"\n"
    ))
    .unwrap();
    let mut strata = vec![0; n];
    for id in 1..=n as i64 {
        let x: f64 = value_of(&c.case(id).unwrap(), "c.p").parse().unwrap();
        // The same value as the sample drawn on its own.
        let alone = mvms_cosim::campaign::expand::random_value(
            11,
            "c.p",
            Distribution::Uniform { low: 0.0, high: 1.0 },
            Sampling::LatinHypercube,
            id as usize - 1,
            n,
        );
        assert_eq!(x, alone);
        strata[((x * n as f64) as usize).min(n - 1)] += 1;
    }
    assert!(strata.iter().all(|&k| k == 1));
}

#[test]
fn what_a_run_cannot_do_is_refused_by_the_check() {
    for (body, reason) in [
        (
            "[[factor]]\nparameter = \"c.p\"\nvalues = [1.0]\n[[factor]]\nname = \"again\"\nparameter = \"c.p\"\nvalues = [2.0]\n",
            "factor again sets it, and so does factor c.p: c.p",
        ),
        (
            "[[factor]]\nparameters = [\"c.p\", \"c.p\"]\nvalues = [[1.0, 2.0]]\n",
            "sets it twice: c.p",
        ),
        ("[[factor]]\nparameter = \"c.p\"\nvalues = [1.0]\nlabels = [\"one\"]\n", "factor c.p: its labels go into a column of the factor's name"),
        (
            "[[factor]]\nparameter = \"c.seed\"\ndistribution = \"relative\"\nnominal = 3.0\npercent = 10.0\n[random]\nsamples = 2\n",
            "a random factor sets c.seed, which is Integer; it needs a Real parameter",
        ),
        ("[[factor]]\nparameter = \"c.p\"\nseeds = 2\n", "a seeds factor sets c.p, which is Real; it needs an Integer parameter"),
        (
            "[[factor]]\nparameter = \"c.p\"\ndistribution = \"uniform\"\nlow = -1e308\nhigh = 1e308\n[random]\nsamples = 2\n",
            "its width is beyond the largest number",
        ),
        ("[[metric]]\nname = \"m\"\nkind = \"rms\"\nsignal = \"c.y\"\nfrom = nan\n", "from = NaN s is not a finite time"),
        (
            "stop = 1.0\nstep = 0.01\n[[metric]]\nname = \"m\"\nkind = \"transmissibility\"\ninput = \"c.y\"\noutput = \"c.y\"\nsegment = 128\nat = 1.0\n",
            "segment 128 is longer than the 101 samples a case records",
        ),
    ] {
        let message = refusal(body);
        assert!(message.contains(reason), "{body}\n=> {message}");
    }
}

#[test]
fn each_case_is_compared_with_its_groups_baseline_of_its_own_seed() {
    let c = parse(
        "[[baseline]]\nname = \"a\"\nset = { \"c.p\" = 0.0 }\nper = [\"c.seed\"]\n\
         [[baseline]]\nname = \"b\"\nset = { \"c.p\" = 1.0 }\nper = [\"c.seed\"]\n\
         [[factor]]\nparameter = \"c.q\"\nvalues = [1.0, 2.0, 3.0]\nbaselines = [\"a\", \"b\", \"a\"]\n\
         [[factor]]\nparameter = \"c.seed\"\nseeds = 4\n",
    )
    .unwrap();
    // Two baselines, four seeds each: ids 0 to -7.
    assert_eq!(c.baseline_ids(), (0..8).map(|k| -k).collect::<Vec<i64>>());
    for case in c.cases() {
        let baseline = c.baseline_case(case.baseline.unwrap()).unwrap();
        // The baseline of the case's group, run with the case's own seed.
        let group = if value_of(&case, "c.q") == "2.0" { "b" } else { "a" };
        assert!(baseline.label.starts_with(&format!("baseline {group}")), "{}", baseline.label);
        assert_eq!(value_of(&baseline, "c.seed"), value_of(&case, "c.seed"));
        assert_eq!(c.baseline_of(case.id), case.baseline);
    }
    for (body, reason) in [
        (
            "[[baseline]]\nname = \"a\"\n[[baseline]]\nname = \"b\"\n[[factor]]\nparameter = \"c.q\"\nvalues = [1.0]\n",
            "one factor names the baseline of each of its levels",
        ),
        (
            "[[baseline]]\nname = \"a\"\n[[factor]]\nparameter = \"c.q\"\nvalues = [1.0]\nbaselines = [\"z\"]\n",
            "no baseline is named z",
        ),
        ("[[baseline]]\nname = \"a\"\n[[baseline]]\nset = {}\n", "needs a name"),
        ("[baseline]\nper = [\"nothing\"]\n", "per names no factor nothing"),
    ] {
        let message = refusal(body);
        assert!(message.contains(reason), "{body}\n=> {message}");
    }
}

#[test]
fn a_search_runs_in_the_realisations_of_the_baseline_it_is_compared_with() {
    let body = "[baseline]\nset = { \"c.p\" = 0.0 }\nper = [\"seed\"]\n\
                [[factor]]\nparameter = \"c.q\"\nvalues = [1.0, 2.0]\n\
                [[factor]]\nname = \"seed\"\nparameter = \"c.seed\"\nvalues = [9, 4, 6]\nrealisations = true\n\
                [[metric]]\nname = \"m\"\nkind = \"rms\"\nsignal = \"c.y\"\n\
                [[requirement]]\nname = \"r\"\nmetric = \"m\"\nmax = 1.0\n\
                [[search]]\nname = \"over\"\nparameter = \"c.p\"\nbracket = [0.0, 1.0]\ntolerance = 0.1\nrequirement = \"r\"\nfraction = 0.6\n\
                [[search]]\nname = \"once\"\nparameter = \"c.p\"\nbracket = [0.0, 1.0]\ntolerance = 0.1\nrequirement = \"r\"\n";
    let c = parse(body).unwrap();
    assert_eq!(c.realisations, Some(1));
    assert_eq!((c.runs_per_evaluation(0), c.runs_per_evaluation(1)), (3, 1));
    let mut ids = BTreeSet::new();
    for k in 0..4 {
        for r in 0..3 {
            let case = c.search_case(0, k, r, 0.5);
            // Realisation r sets the r-th seed and is compared with the open loop of that seed.
            let seed = ["9", "4", "6"][r];
            assert_eq!(value_of(&case, "c.seed"), seed);
            assert_eq!(value_of(&c.baseline_case(case.baseline.unwrap()).unwrap(), "c.seed"), seed);
            assert!(ids.insert(case.id), "two runs share the id {}", case.id);
            assert_eq!(mvms_cosim::campaign::expand::search_of_id(case.id), Some((0, 3 * k + r)));
            // Above every grid case's id.
            assert!(case.id > MAX_CASES as i64);
        }
    }
    // A search that is not over the realisations runs in the first, against its open loop.
    let once = c.search_case(1, 0, 0, 0.5);
    assert_eq!(value_of(&once, "c.seed"), "9");
    assert_eq!(value_of(&c.baseline_case(once.baseline.unwrap()).unwrap(), "c.seed"), "9");
    assert_eq!(c.reference_realisation(), Some(("c.seed".to_string(), "9".to_string())));
    // Refused: a labelled factor as a second realisations factor, a fraction outside (0, 1].
    let two = body.replace("values = [1.0, 2.0]\n", "values = [1.0, 2.0]\nrealisations = true\n");
    assert!(parse(&two).unwrap_err().to_string().contains("only one factor may hold the realisations"));
    let labelled = body.replace("values = [9, 4, 6]\n", "values = [9, 4, 6]\nlabels = [\"x\", \"y\", \"z\"]\n");
    assert!(parse(&labelled)
        .unwrap_err()
        .to_string()
        .contains("realisations are the seeds or the levels of one parameter"));
    let wide = body.replace("fraction = 0.6", "fraction = 1.5");
    assert!(parse(&wide).unwrap_err().to_string().contains("fraction 1.5 must lie in (0, 1]"));
    let without = body.replace("realisations = true\n", "");
    assert!(parse(&without).unwrap_err().to_string().contains("fraction needs a factor of realisations"));
}
