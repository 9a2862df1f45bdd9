//! The `mvms` command line.

use std::process::ExitCode;

fn usage() -> &'static str {
    "usage: mvms <command>\n\
     commands:\n  \
       list                       the FMUs this build exports\n  \
       describe <model>           print a model's modelDescription.xml\n"
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.iter().map(String::as_str).collect::<Vec<_>>().as_slice() {
        ["list"] => {
            for spec in mvms::model::registry() {
                println!("{:<24} {}", spec.identifier, spec.description);
            }
            ExitCode::SUCCESS
        }
        ["describe", id] => match mvms::model::find_by_identifier(id) {
            Some(spec) => match mvms::describe::model_description(spec) {
                Ok(xml) => {
                    print!("{xml}");
                    ExitCode::SUCCESS
                }
                Err(e) => {
                    eprintln!("mvms: {e}");
                    ExitCode::FAILURE
                }
            },
            None => {
                eprintln!("mvms: no model named {id}; `mvms list` shows them");
                ExitCode::FAILURE
            }
        },
        _ => {
            eprint!("{}", usage());
            ExitCode::from(2)
        }
    }
}
