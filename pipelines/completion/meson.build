# SPDX-License-Identifier: MIT
# bash completion for regolith, generated from the option tables (pipelines/cli.c); bash-completion
# loads it by the command's name from <datadir>/bash-completion/completions/regolith.
regolith_completion = custom_target('regolith-completion',
  output : 'regolith',
  command : [regolith_exe, 'help', '--bash-completion'],
  capture : true,
  install : true,
  install_dir : get_option('datadir') / 'bash-completion' / 'completions')
