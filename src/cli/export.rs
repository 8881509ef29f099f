//! `holodesign export`: validate a design's method and, when it passes, write the renderer
//! configuration (JSON, `schema/renderer.schema.json`).

use anyhow::bail;
use clap::Args;
use holodesign::export;

use super::Outcome;
use super::output::{check_output_file, write_atomic};
use super::validate::{ValidateArgs, Validated, print_report, request, validated};

/// Arguments of `export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// The validation to run; its first method is the one exported, and `-o` names the
    /// renderer configuration written.
    #[command(flatten)]
    validate: ValidateArgs,
}

/// Run `export`.
pub fn run(args: ExportArgs) -> anyhow::Result<Outcome> {
    let mut v = args.validate;
    let Some(path) = v.output.take() else {
        bail!("output: name the renderer configuration to write with -o FILE");
    };
    if v.config.is_some() {
        bail!(
            "config: export validates a design; re-check an exported file with `validate --config`"
        );
    }
    check_output_file("output", &path)?;
    v.method.methods.truncate(1);
    let Validated {
        request,
        design,
        report,
    } = validated(request(&v)?, v.quiet)?;
    print_report(&report);
    if let Some(m) = report.methods.first()
        && !m.passed
    {
        eprintln!(
            "holodesign export: not written: '{}' reached {} dB against the {} dB tolerance; export refuses a design that did not pass",
            m.label,
            holodesign::format::db(m.worst_psnr_db),
            report.tolerance_psnr_db
        );
        return Ok(Outcome::CheckFailed);
    }
    let config = export::config(&request, &design, &report, &request.plan.methods[0])?;
    write_atomic(&path, serde_json::to_string_pretty(&config)?.as_bytes())?;
    println!("wrote {}", path.display());
    Ok(Outcome::Success)
}
