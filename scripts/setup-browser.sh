# Sourced by the browser tests after setup-web.sh: Debian's Chromium (never a downloaded
# browser) and the npm packages that drive it, installed only when missing.

if [ ! -x /usr/bin/chromium ]; then
  echo "installing chromium"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq chromium >/dev/null
fi

# npm ci only when the packages are missing or package-lock.json changed since.
if [ ! -d node_modules/playwright-core ] || [ package-lock.json -nt node_modules/.tidepool-installed ]; then
  npm ci --no-audit --no-fund --loglevel=error
  touch node_modules/.tidepool-installed
fi
