#!/usr/bin/env bash
# Gradescope's setup: run once, as root, when the autograder's image is built. Installs mailsim in a venv of its
# own and makes the unprivileged user the students' nodes run as.
set -euo pipefail
apt-get install -y python3 python3-venv python3-pip
python3 -m venv /opt/mailsim
# the course's copy of mailsim, e.g. "mailsim @ git+https://github.com/COURSE/mailsim"
/opt/mailsim/bin/python -m pip install "${MAILSIM_PACKAGE:-mailsim}"
id student >/dev/null 2>&1 || useradd --no-create-home --shell /usr/sbin/nologin student
