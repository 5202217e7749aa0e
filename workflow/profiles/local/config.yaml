# snakemake --profile workflow/profiles/local --config sweep=FILE: every job on this machine,
# as many cores at once as it has.
cores: all
rerun-incomplete: true
keep-going: true
printshellcmds: true
