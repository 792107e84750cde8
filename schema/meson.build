# The numbered migrations, in order; embed.py checks the numbering and turns
# them into C strings that the binary applies under PRAGMA user_version.
migrations = files('001_init.sql', '002_reduction_detail.sql', '003_compare_views.sql',
  '004_cell_views.sql', '005_identity.sql', '006_lineage.sql', '007_campaign_status.sql',
  '008_runs_count.sql', '009_spectrum_check.sql', '010_run_timing.sql', '011_controller.sql', '012_plan.sql', '013_plan_runs.sql',
  '014_plan_drive.sql', '015_monte_carlo_error.sql', '016_run_model.sql',
  '017_mu_d_distribution.sql')

python = find_program('python3')
migrations_c = custom_target('migrations',
  input: ['embed.py'] + migrations,
  output: 'migrations.c',
  command: [python, '@INPUT0@', '@OUTPUT@', migrations])
